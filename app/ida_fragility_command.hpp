#pragma once
// `bridgepound fragility STUDY.toml | RESULTS.csv [--seat-width W] [--jobs N] [--out DIR]
// [--force]`: fragility curves from an incremental dynamic analysis
// (include/bridgepound/study/ida.hpp): a study with [intensity] stripes is run (as sweep
// runs it; over MPI ranks, run it with `mpirun ... sweep` and give its results.csv here),
// and for each model and limit state (contact, unseating) a lognormal curve fitted to the
// records that reach it at each stripe: fragility.json, stripes.csv, fragility.csv (the
// curves), fragility.png and, for a study, results.csv.

#include <string>

namespace bridgepound::cli {

/// True for a file `fragility` reads as an IDA: a study (.toml) or a sweep's results.csv.
bool is_ida_input(const std::string& file);

int cmd_ida_fragility(const std::string& file, const std::string& seat_width, int jobs, const std::string& out,
                      bool force);

}  // namespace bridgepound::cli
