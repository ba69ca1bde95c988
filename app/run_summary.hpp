#pragma once
// What `run` prints: the analysis's main figures on the console (the files hold the rest).

#include <filesystem>
#include <string>

#include "bridgepound/run/run.hpp"
#include "console_units.hpp"

namespace bridgepound::cli {

/// "wilson-theta (theta = 1.4)", "exact", ...
std::string integrator_text(const integrate::SolverSettings& s);

/// The summary of a run written to `dir`: the source study's bridge's figures, or each
/// frame's, hinge's and abutment's for a bridge of frames.
void print_run_summary(const run::Analysis& a, const std::filesystem::path& dir, const ConsoleUnits& u);

}  // namespace bridgepound::cli
