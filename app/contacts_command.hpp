#pragma once
// `bridgepound contacts BRIDGE.toml [--motion ...] [--duration ...] [--scale ...] [--set KEY=VALUE]
// [--restitution 0.4,0.6,0.8] [--stiffness-factors F,...] [--no-sweep] [--rtol R] [--out DIR] [--force]`:
// every contact law of model 2 on one bridge and record (include/bridgepound/contact/compare.hpp),
// and `run --model 2 --contact LAW`.
//
// Wiring into app/main.cpp:
//   const auto contacts_cmd = bridgepound::cli::add_contacts_command(app);
//   if (contacts_cmd) return contacts_cmd();
// and in cmd_run, for --contact other than classical, run_contact_analysis(...).

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "bridgepound/io/bridge_file.hpp"

namespace bridgepound::cli {

class ContactsCommand {
 public:
  struct State;
  explicit ContactsCommand(std::shared_ptr<State> state) : state_(std::move(state)) {}
  /// True after CLI::App::parse if `contacts` was on the command line.
  explicit operator bool() const;
  /// Runs the comparison and writes its folder; returns 0. Throws InputError / NumericalError.
  int operator()() const;

 private:
  std::shared_ptr<State> state_;
};

ContactsCommand add_contacts_command(CLI::App& app);

/// `run BRIDGE --model 2 --contact LAW` for a law other than classical: one analysis with
/// contact elements, its files in `out` (default: BRIDGE-model2-LAW). Returns 0.
int run_contact_analysis(const std::string& bridge_file, const std::string& law,
                         const std::vector<io::Override>& overrides, const std::string& out, bool force,
                         bool no_history);

}  // namespace bridgepound::cli
