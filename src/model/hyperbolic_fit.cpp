// The hyperbolic backfill's envelope as a piecewise-linear fit (model::hyperbolic_fit), and
// the fit's force and area at a closure.

#include <algorithm>
#include <cmath>

#include "bridgepound/model/model.hpp"

namespace bridgepound::model {

namespace {

double hyperbola(double a, double b, double d) { return d / (a + b * d); }

/// The segment of closure d: the last breakpoint at or below it.
std::size_t segment_of(const std::vector<double>& d_m, double d) {
  const auto it = std::upper_bound(d_m.begin(), d_m.end(), d);
  return it == d_m.begin() ? 0 : static_cast<std::size_t>(it - d_m.begin()) - 1;
}

}  // namespace

HyperbolicFit hyperbolic_fit(double k_max, double rf, double f_ult) {
  // F = d / (a + b d), a = 1/K, b = R_f / F_ult; F'' ~ (a + b d)^-3, so chords of equal error
  // have lengths ~ (a + b d)^(3/2): equal steps of phi = 1/sqrt(a) - 1/sqrt(a + b d).
  const double a = 1.0 / k_max, b = rf / f_ult;
  const double f_end = 0.95 / b, d_end = f_end * a / (1.0 - b * f_end);
  const double phi_end = 1.0 / std::sqrt(a) - 1.0 / std::sqrt(a + b * d_end);
  HyperbolicFit fit;
  const int n = kHyperbolicSegments - 1;  // interpolating segments, then the last at the slope
  for (int i = 0; i <= n; ++i) {
    const double phi = phi_end * i / n;
    const double r = 1.0 / std::sqrt(a) - phi;
    const double d = i == 0 ? 0.0 : i == n ? d_end : (1.0 / (r * r) - a) / b;
    fit.d_m.push_back(d);
    fit.force_N.push_back(hyperbola(a, b, d));
  }
  // The last segment: from d_end at the hyperbola's slope there, a / (a + b d)^2; given as
  // its point at 2 d_end.
  const double slope = a / ((a + b * d_end) * (a + b * d_end));
  fit.d_m.push_back(2.0 * d_end);
  fit.force_N.push_back(fit.force_N.back() + slope * d_end);
  fit.end_m = d_end;
  GapSpring g;
  g.envelope_m = fit.d_m, g.envelope_N = fit.force_N;
  constexpr int kSamples = 20000;
  for (int i = 0; i <= kSamples; ++i) {
    const double d = d_end * i / kSamples;
    fit.max_error_N = std::max(fit.max_error_N, std::abs(envelope_force(g, d) - hyperbola(a, b, d)));
  }
  return fit;
}

double envelope_force(const GapSpring& g, double d) {
  if (!(d > 0.0)) return 0.0;
  const auto& x = g.envelope_m;
  const auto& f = g.envelope_N;
  const std::size_t j = std::min(segment_of(x, d), x.size() - 2);  // (beyond the last point: its segment on)
  return f[j] + (f[j + 1] - f[j]) / (x[j + 1] - x[j]) * (d - x[j]);
}

double envelope_work(const GapSpring& g, double d) {
  if (!(d > 0.0)) return 0.0;
  const auto& x = g.envelope_m;
  const auto& f = g.envelope_N;
  double w = 0.0;
  for (std::size_t j = 0; j + 1 < x.size(); ++j) {
    const bool last = j + 2 == x.size();
    const double to = last ? d : std::min(d, x[j + 1]);
    if (to <= x[j]) break;
    w += 0.5 * (f[j] + envelope_force(g, to)) * (to - x[j]);
  }
  return w;
}

}  // namespace bridgepound::model
