#pragma once
// `bridgepound sensitivity STUDY.toml [--samples N] [--output KEY] [--model M] [--bootstrap B]
// [--jobs J] [--out DIR] [--force]`: first-order and total Sobol indices of one output over a
// study's factors (include/bridgepound/study/sensitivity.hpp), their analyses run as a
// sweep's (in parallel, and over MPI ranks in the MPI build). Writes sensitivity.csv
// (parameter,first_order,total and their interval bounds), sensitivity.json, samples.csv
// (every analysis, as a sweep's results.csv) and sensitivity.png (a bar chart).

#include <string>

#include "subcommand.hpp"

namespace bridgepound::cli {

Subcommand add_sensitivity_command(CLI::App& app, const std::string& version);

}  // namespace bridgepound::cli
