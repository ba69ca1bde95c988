#pragma once
// `bridgepound export opensees BRIDGE.toml --model 1|2|3 [--calibration calibration.json]
// [--python] [--out FILE] [--motion ...] [--duration ...] [--scale ...] [--dt ...]
// [--integrator ...] [--theta ...] [--gamma ...] [--beta ...] [--alpha ...]
// [--contact-stiffness N/m] [--set KEY=VALUE]...`: an OpenSees script of a model
// (docs/opensees.md), written to FILE (never over an existing file) or to stdout.
//
// Wiring into app/main.cpp (beside the other subcommands, and in the dispatching try block):
//   const auto export_cmd = bridgepound::cli::add_export_command(app, kVersion);
//   if (export_cmd) return export_cmd();

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace bridgepound::cli {

class ExportCommand {
 public:
  struct State;
  explicit ExportCommand(std::shared_ptr<State> state) : state_(std::move(state)) {}
  /// True after CLI::App::parse if `export opensees` was on the command line.
  explicit operator bool() const;
  /// Writes the script; returns 0. Throws bridgepound::InputError (exit 2: bad input, an
  /// existing --out file) and NumericalError like the other commands.
  int operator()() const;

 private:
  std::shared_ptr<State> state_;
};

/// Registers `export` (with its one subcommand `opensees`) on `app`. `version` goes into the
/// script's header, e.g. "bridgepound 0.1.0".
ExportCommand add_export_command(CLI::App& app, const std::string& version);

}  // namespace bridgepound::cli
