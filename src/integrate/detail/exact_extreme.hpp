#pragma once
/// The exact trajectory's extreme of one dof inside a step (Engine::exact_interior_extreme),
/// for the translation units that note extremes: the ledger's and the kernels'.

#include "engine.hpp"
#include "locate_crossing.hpp"

namespace bridgepound::integrate::detail {

template <class Note>
void Engine::exact_interior_extreme(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t, double h,
                                    int dd, Note&& note) {
  exact_interior_extreme_of(mask, k0, k1, t, h, [dd](const Vec& y) { return y(dd); }, note);
}

template <class Of, class Note>
void Engine::exact_interior_extreme_of(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t,
                                       double h, Of&& of, Note&& note) {
  {
    // The exact trajectory's extreme: where the dof's velocity changes sign in the step,
    // located on exact sub-steps from the guess of the velocity's quadratic (a linear in
    // the step), by Newton's steps with the exact acceleration as v's slope. Once a step
    // d = v / a is within 1e-6 h, the extreme is x - v d / 2 at s - d, in error by about
    // |jerk| d^3 / 6 and omega d^2: x* far below its rounding, its time within 1e-12 h.
    // Where Newton strays, a bracketing search to 1e-10 h (near the extreme x is flat,
    // x* - |a| (s - s*)^2 / 2, so that too puts x* below its rounding).
    const double v0 = of(k0.v), v1 = of(k1.v);
    if (!(v0 * v1 < 0.0)) return;
    const double sign = v0 > 0.0 ? 1.0 : -1.0;  // f = sign v falls through zero
    Kinematics p;
    double guess = std::numeric_limits<double>::quiet_NaN(), slope = guess;
    double roots[2];
    const double a0 = of(k0.a), a1 = of(k1.a);
    const int nr = quadratic_roots((a1 - a0) / (2.0 * h), a0, v0, h, roots);
    for (int i = 0; i < nr; ++i)
      if (roots[i] > 0.0 && roots[i] < h) guess = roots[i], slope = sign * (a0 + (a1 - a0) * roots[i] / h);
    double s = guess;  // (a NaN guess: no Newton step)
    for (int it = 0; it < 8 && s > 0.0 && s < h; ++it) {
      step(mask, k0, t, s, p, false);
      const double v = of(p.v), d = v / of(p.a);
      if (std::abs(d) <= 1e-6 * h) {
        if (!(s - d > 0.0 && s - d < h)) break;
        note(of(p.x) - 0.5 * v * d, t + (s - d));
        return;
      }
      s -= d;
    }
    auto f = [&](double tau) {
      step(mask, k0, t, tau, p, false);
      return sign * of(p.v);
    };
    double tau = locate_crossing(f, 0.0, h, sign * v0, sign * v1, 1e-10 * h, guess, slope, 100);
    if (!(tau >= 0.0)) tau = guess >= 0.0 ? guess : 0.5 * h;  // not closed: the best estimate
    step(mask, k0, t, tau, p, false);
    note(of(p.x), t + tau);
  }
}

}  // namespace bridgepound::integrate::detail
