#pragma once
// A subcommand of the command line (app/main.cpp's list): whether it was the one given,
// and what runs it then (its exit status; errors thrown as main's dispatch expects).

#include <CLI/CLI.hpp>

#include <functional>
#include <utility>

namespace bridgepound::cli {

/// A subcommand of the command line and what runs it when it is the one given.
struct Subcommand {
  Subcommand(const CLI::App* app, std::function<int()> run_it)
      : given([app] { return static_cast<bool>(*app); }), run(std::move(run_it)) {}
  Subcommand(std::function<bool()> given_if, std::function<int()> run_it)
      : given(std::move(given_if)), run(std::move(run_it)) {}
  std::function<bool()> given;
  std::function<int()> run;
};

}  // namespace bridgepound::cli
