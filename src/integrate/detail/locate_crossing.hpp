#pragma once
/// Event location: the first point past a switching function's crossing inside a step.

#include <algorithm>
#include <cmath>
#include <limits>

namespace bridgepound::integrate::detail {

/// The first point on the violated side of a crossing of f in (lo, hi], f(lo) > 0 > f(hi):
/// a point c with f(c) <= 0 no further than tol past the crossing, or, where f is known
/// only to its rounding `noise` (> 0), as far past it as that noise allows. From `guess`
/// (the step's cubic interpolant's crossing, or NaN for regula falsi) a Newton step with
/// `slope` (the cubic's f' there, or NaN), then secant steps through the latest two
/// evaluations, kept inside the bracket. It ends when the bracket is no wider than tol,
/// when a step falls below tol/2 from a point on the violated side (from the valid side,
/// the next evaluation is tol/2 across), or at a point on the violated side with |f| <=
/// noise (from a point on the valid side with f <= noise, the next evaluation is
/// 2 noise / |f'| across, and ends there if on the violated side); a bracket that has not
/// halved in four evaluations is bisected. (Near a grazing crossing f is rounding noise:
/// the secant's steps fall below tol there too, where a bracket would close only by
/// chance.) NaN after max_evals.
template <class F>
double locate_crossing(F&& f, double lo, double hi, double flo, double fhi, double tol, double guess, double slope,
                       int max_evals, double noise = 0.0) {
  if (hi - lo <= tol) return hi;  // (a bracket that narrow has no room for the clamp below)
  double xp = 0.0, fp = 0.0;
  bool has_prev = false, across = false;
  double c = guess > lo && guess < hi ? guess : hi - fhi * ((hi - lo) / (fhi - flo));
  double width = hi - lo;
  for (int evals = 0, since = 0; evals < max_evals; ++evals) {
    c = std::min(std::max(c, lo + 0.25 * tol), hi - 0.25 * tol);
    const double fc = f(c);
    if (fc > 0.0) {
      lo = c, flo = fc;
    } else if (fc < 0.0) {
      hi = c, fhi = fc;
    } else {
      return c;  // on the boundary itself
    }
    if (hi - lo <= tol) return hi;
    if (fc < 0.0 && (across || fc >= -noise)) return c;  // at the crossing to its rounding
    if (fc > 0.0 && fc <= noise) {
      // The crossing is within the noise of c: one evaluation across it.
      const double drop = (flo - fhi) / (hi - lo);  // |f'|, from the bracket
      double next = c + std::max(0.5 * tol, 2.0 * noise / drop);
      if (!(next < hi)) next = 0.5 * (c + hi);
      across = true;
      xp = c, fp = fc, has_prev = true;
      c = next;
      continue;
    }
    across = false;
    double next = has_prev && fc != fp ? c - fc * ((c - xp) / (fc - fp))
                  : slope < 0.0        ? c - fc / slope
                                       : hi - fhi * ((hi - lo) / (fhi - flo));
    if (std::abs(next - c) <= 0.5 * tol) {
      if (fc < 0.0) return c;
      next = c + 0.5 * tol;
    }
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (++since == 4) {
      if (hi - lo > 0.5 * width) next = 0.5 * (lo + hi);
      since = 0, width = hi - lo;
    }
    xp = c, fp = fc, has_prev = true;
    c = next;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace bridgepound::integrate::detail
