#pragma once
// `bridgepound motion SOURCE --spectrum [--damping Z] [--out DIR] [--force]`: the record's
// linear elastic response spectrum (include/bridgepound/motion/spectrum.hpp) into DIR:
// spectrum.csv, spectrum.png (gnuplot; its .dat and .gp where gnuplot is missing), and a
// short table on stdout.

#include <string>

#include "bridgepound/motion/ground_motion.hpp"

namespace bridgepound::cli {

/// Writes the spectrum of `record` (as read) at damping ratio `zeta`; `out` empty: a new
/// folder named after the source. Returns 0. Throws InputError for bad input.
int write_spectrum(const motion::GroundMotion& record, double zeta, const std::string& out, bool force);

}  // namespace bridgepound::cli
