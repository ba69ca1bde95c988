#pragma once
/// What a set of results across records says (a suite's spectra, a sweep's cases per
/// parameter point): median, log-standard deviation, 16th and 84th percentiles.

#include <vector>

namespace bridgepound::core {

struct Spread {
  int count = 0;
  double median = 0.0;
  double p16 = 0.0, p84 = 0.0;  ///< percentiles, linear between order statistics (Hyndman-Fan 7)
  double log_std = 0.0;         ///< standard deviation of ln value (n - 1); NaN if a value is <= 0 or count < 2
};

/// The spread of `values` (at least one, each finite).
Spread spread(std::vector<double> values);

/// The q-quantile (0 <= q <= 1) of sorted values, linear between order statistics.
double quantile_sorted(const std::vector<double>& sorted, double q);

}  // namespace bridgepound::core
