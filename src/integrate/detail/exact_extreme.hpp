#pragma once
/// The exact trajectory's extreme of one dof inside a step (Engine::exact_interior_extreme),
/// for the translation units that note extremes: the ledger's and the kernels'.

#include "engine.hpp"
#include "locate_crossing.hpp"

namespace bridgepound::integrate::detail {

template <class Note>
void Engine::exact_interior_extreme(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t, double h,
                                    int dd, Note&& note) {
  const StateSystem& sys = systems_[mask];
  if (sys.diagonal && s_.integrator == model::IntegratorKind::kExact) {
    // The dofs do not interact: a sub-step of dof dd alone is what the whole state's
    // exact series gives for it (Stepper::series_dof), where that series is the step.
    const int j = sys.group[dd], mj = sys.master[j];
    const double q = k0.x(mj), qd = k0.v(mj), ag0 = ag_(t);  // (as Engine::reduce has them)
    auto probe = [&](double s, double& x, double& v, double& a) {
      if (!(stepper_.series_rate() * s <= 1.0)) return false;
      Stepper::SeriesScales scales;
      Stepper::series_dof(sys, j, sys.fr(j), q, qd, ag0, ag_(t + s), s, x, v, a, scales);
      x += sys.s0(dd);
      return true;
    };
    exact_interior_extreme_of(mask, k0, k1, t, h, [dd](const Vec& y) { return y(dd); }, note, probe);
    return;
  }
  exact_interior_extreme_of(mask, k0, k1, t, h, [dd](const Vec& y) { return y(dd); }, note);
}

template <class Of, class Note, class Probe>
void Engine::exact_interior_extreme_of(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t,
                                       double h, Of&& of, Note&& note, Probe&& probe) {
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
    // The quantity's x, v and a at s into the step: by `probe` where it can, else from
    // the whole state's sub-step.
    double px = 0.0, pv = 0.0, pa = 0.0;
    auto at = [&](double s) {
      if (probe(s, px, pv, pa)) return;
      step(mask, k0, t, s, p, false);
      px = of(p.x), pv = of(p.v), pa = of(p.a);
    };
    double s = guess;  // (a NaN guess: no Newton step)
    for (int it = 0; it < 8 && s > 0.0 && s < h; ++it) {
      at(s);
      const double v = pv, d = v / pa;
      if (std::abs(d) <= 1e-6 * h) {
        if (!(s - d > 0.0 && s - d < h)) break;
        note(px - 0.5 * v * d, t + (s - d));
        return;
      }
      s -= d;
    }
    auto f = [&](double tau) {
      at(tau);
      return sign * pv;
    };
    double tau = locate_crossing(f, 0.0, h, sign * v0, sign * v1, 1e-10 * h, guess, slope, 100);
    if (!(tau >= 0.0)) tau = guess >= 0.0 ? guess : 0.5 * h;  // not closed: the best estimate
    at(tau);
    note(px, t + tau);
  }
}

}  // namespace bridgepound::integrate::detail
