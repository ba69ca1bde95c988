#pragma once
/// How closely two deck responses agree (physics.md, Agreement): model 2 against the
/// calibrated model 3, or any two runs on the same output grid.

#include "bridgepound/integrate/simulate.hpp"

namespace bridgepound::run {

struct Agreement {
  double peak_ratio = 0.0;            ///< max|x_b| / max|x_a|
  double rms_error_rel = 0.0;         ///< sqrt(sum (x_b - x_a)^2 / sum x_a^2)
  double correlation = 0.0;           ///< Pearson coefficient of x_a and x_b
  double energy_rms_error_rel = 0.0;  ///< the same two for the deck-energy histories
  double energy_correlation = 0.0;
};

/// Compares the deck histories of `a` (the reference) and `b`. Both must have been run
/// with history on the same output times; throws std::invalid_argument otherwise.
Agreement agreement(const integrate::RunResult& a, int deck_a, const integrate::RunResult& b, int deck_b);

}  // namespace bridgepound::run
