#include "bridgepound/core/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bridgepound::core {

double quantile_sorted(const std::vector<double>& v, double q) {
  if (v.empty()) throw std::invalid_argument("quantile of no values");
  const double h = (static_cast<double>(v.size()) - 1.0) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Spread spread(std::vector<double> v) {
  if (v.empty()) throw std::invalid_argument("the spread of no values");
  std::sort(v.begin(), v.end());
  Spread s;
  s.count = static_cast<int>(v.size());
  s.median = quantile_sorted(v, 0.5);
  s.p16 = quantile_sorted(v, 0.16);
  s.p84 = quantile_sorted(v, 0.84);
  s.log_std = std::numeric_limits<double>::quiet_NaN();
  if (v.size() >= 2 && v.front() > 0.0) {
    double m = 0.0;
    for (double x : v) m += std::log(x);
    m /= static_cast<double>(v.size());
    double ss = 0.0;
    for (double x : v) ss += (std::log(x) - m) * (std::log(x) - m);
    s.log_std = std::sqrt(ss / (static_cast<double>(v.size()) - 1.0));
  }
  return s;
}

}  // namespace bridgepound::core
