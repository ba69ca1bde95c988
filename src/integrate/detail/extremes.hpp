#pragma once
/// Extremes inside a step: the deck's displacement on the step's cubic, a quantity's range
/// on a cubic or on its cubic Hermite interpolant.

#include <algorithm>
#include <cmath>
#include <limits>

#include "bridgepound/integrate/simulate.hpp"
#include "linear_algebra.hpp"

namespace bridgepound::integrate::detail {

/// Within a step the method's displacement is the cubic
///   x(s) = x0 + v0 s + a0 s^2/2 + (a1 - a0) s^3 / (6h),
/// which meets the step's end values exactly; its extremes where v(s) = 0 are the peaks.
/// (Out of line: the kernels reach it rarely, and inlined it crowds their loops' registers.)
template <class Note>
[[gnu::noinline]] void cubic_extremes(double x0, double v0, double a0, double a1, double t, double h, Note&& note) {
  double roots[2];
  const int nr = quadratic_roots((a1 - a0) / (2.0 * h), a0, v0, h, roots);
  for (int i = 0; i < nr; ++i) {
    const double s = roots[i];
    if (!(s > 0.0 && s < h)) continue;
    note(x0 + s * (v0 + s * (0.5 * a0 + s * (a1 - a0) / (6.0 * h))), t + s);
  }
}

/// The deck's extremes as the kernels keep them, in locals: a store through the RunResult
/// each step would make the compiler reload the recurrence after it (they might alias).
struct DeckExtremes {
  double max, min, peak, t_peak;
  explicit DeckExtremes(const RunResult& r)
      : max(r.deck_max_x_m), min(r.deck_min_x_m), peak(r.deck_peak_abs_x_m), t_peak(r.deck_peak_time_s) {}
  void note(double x, double t) {
    max = std::max(max, x);
    min = std::min(min, x);
    if (std::abs(x) > peak) peak = std::abs(x), t_peak = t;
  }
  /// The step's cubic (cubic_extremes) at its interior extremes. Where its reach,
  /// |x(s) - x0| <= h |v0| + h^2 (|a0|/2 + |a1 - a0|/6), with a margin far above the
  /// rounding of its evaluation, keeps it strictly between min and max, no point of it can
  /// change the extremes (|x| < max(|min|, |max|) <= peak too), and none is computed.
  void note_cubic(double x0, double v0, double a0, double a1, double t, double h) {
    const double reach = h * (std::abs(v0) + h * (0.5 * std::abs(a0) + std::abs(a1 - a0) / 6.0));
    const double bound = reach + 1e-12 * (std::abs(x0) + reach);
    if (x0 + bound < max && x0 - bound > min) return;
    cubic_extremes(x0, v0, a0, a1, t, h, [this](double x, double at) { note(x, at); });
  }
  void to(RunResult& r) const {
    r.deck_max_x_m = max, r.deck_min_x_m = min, r.deck_peak_abs_x_m = peak, r.deck_peak_time_s = t_peak;
  }
};

/// The running max and min of one quantity (a dof's displacement or velocity, a gap's rate).
struct Range {
  double max = -std::numeric_limits<double>::infinity(), min = std::numeric_limits<double>::infinity();
  void note(double q) {
    max = std::max(max, q);
    min = std::min(min, q);
  }
  /// q(s) = q0 + d1 s + d2 s^2 + d3 s^3 on a step of length h at its stationary points inside
  /// (0, h), where the cubic's reach, h |d1| + h^2 |d2| + h^3 |d3| (with a margin far above
  /// its evaluation's rounding), can take it out of [min, max]; elsewhere none can.
  void note_cubic(double q0, double d1, double d2, double d3, double h) {
    const double reach = h * (std::abs(d1) + h * (std::abs(d2) + h * std::abs(d3)));
    const double bound = reach + 1e-12 * (std::abs(q0) + reach);
    if (q0 + bound < max && q0 - bound > min) return;
    double roots[2];
    const int nr = quadratic_roots(3.0 * d3, 2.0 * d2, d1, h, roots);
    for (int i = 0; i < nr; ++i)
      if (roots[i] > 0.0 && roots[i] < h) note(q0 + roots[i] * (d1 + roots[i] * (d2 + roots[i] * d3)));
  }
  /// A velocity's step by its cubic Hermite interpolant through (v0, a0) and (v1, a1).
  void note_hermite(double v0, double a0, double v1, double a1, double h) {
    const double dv = (v1 - v0) / h;
    const double d2 = (3.0 * dv - 2.0 * a0 - a1) / h, d3 = (a0 + a1 - 2.0 * dv) / (h * h);
    if (std::isfinite(d3) && std::isfinite(d2)) note_cubic(v0, a0, d2, d3, h);  // (a sub-step too short to matter)
  }
};

}  // namespace bridgepound::integrate::detail
