#pragma once
// `bridgepound motion SOURCE... --spectrum [--damping Z] [--out DIR] [--force]`: the linear
// elastic response spectrum (include/bridgepound/motion/spectrum.hpp) of one record, or of
// a suite (several records, a folder's *.at2 files, a glob or a *.suite file: motion/suite.hpp) with its median, 16th and 84th
// percentiles and log-standard deviation, into DIR: spectrum.csv (and for a suite
// spectra.csv, every record's), spectrum.png (gnuplot; its .dat and .gp where gnuplot is
// missing), and a short table on stdout.

#include <string>
#include <vector>

#include "bridgepound/motion/ground_motion.hpp"

namespace bridgepound::cli {

/// Writes the spectrum of `records` (as read; one record, or a suite) at damping ratio
/// `zeta`; `out` empty: a new folder named after the (first) source. Returns 0. Throws
/// InputError for bad input.
int write_spectrum(const std::vector<motion::GroundMotion>& records, double zeta, const std::string& out, bool force);

}  // namespace bridgepound::cli
