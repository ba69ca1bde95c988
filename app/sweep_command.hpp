#pragma once
// `bridgepound sweep STUDY.toml [--jobs N] [--out DIR] [--force] [--resume]`: a study's cases
// in parallel (and over MPI ranks in the MPI build, app/mpi/), one results.csv, a journal
// to resume from (include/bridgepound/study/study.hpp, journal.hpp).

#include <string>

#include "subcommand.hpp"

namespace bridgepound::cli {

/// The `sweep` subcommand; `version` goes into the journal's fingerprint.
Subcommand add_sweep_command(CLI::App& app, const std::string& version);

}  // namespace bridgepound::cli
