#pragma once
/// The energy ledger (physics.md, Energy; docs/theory.md §7) and the extremes inside a step:
/// the input, dashpot, damper and plastic work of a step, the stored energy of a state, and
/// the deck's (and with track_extremes every dof's and tracked rate's) extremes. Inline: the
/// general step calls them at every step and event (general_step.cpp, kernels.cpp).

#include <algorithm>
#include <cmath>

#include "engine.hpp"
#include "exact_extreme.hpp"

namespace bridgepound::integrate::detail {

inline double Engine::strain(std::uint32_t mask, const Vec& x) const {
  const StateSystem& sys = systems_[mask];
  double e = 0.0;
  for (const Link& l : sys.springs) {
    double u = pair_u(l.a, l.b, x);
    if (l.has_offset) u += link_offset(l);
    e += 0.5 * l.k_N_per_m * u * u;
  }
  for (const Link& l : sys.forces) e += l.stored_J;
  return e;
}

inline double Engine::power_of(const std::vector<Link>& links, const Vec& v) {
  double p = 0.0;
  for (const Link& l : links) {
    const double ud = pair_u(l.a, l.b, v);
    p += l.c_N_s_per_m * ud * ud;
  }
  return p;
}

inline double Engine::dashpot_power(std::uint32_t mask, const Vec& v) const {
  return power_of(systems_[mask].dashpots, v);
}

inline double Engine::damper_power(std::uint32_t mask, const Vec& v) const {
  return power_of(systems_[mask].dampers, v);
}

inline void Engine::accumulate(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t, double h) {
  // Simpson's rule on the method's own interpolant: within a step the acceleration is
  // linear, so v(s) is quadratic and v(h/2) = v0 + h (3 a0 + a1) / 8. With a_g linear too,
  // the input power is a cubic and Simpson integrates it exactly; the dashpot powers
  // (quartics) to O(h^5). What is left in the balance is the integrator's own error.
  // The load is the one the integrator saw: a_g linear between the step's ends. A constant
  // force's work is F du, exactly.
  for (const Link& l : systems_[mask].forces)
    energy_.plastic_J += l.force_N * (pair_u(l.a, l.b, k1.x) - pair_u(l.a, l.b, k0.x));
  const double ag0 = ag_(t), ag1 = ag_(t + h);
  if (s_.integrator == model::IntegratorKind::kExact) {
    // Three-point Gauss-Legendre on the exact trajectory (error O(h^7)), so the ledger of
    // the exact integrator is exact to about the precision of its events.
    StateSystem& sys = systems_[mask];
    const bool nominal = h == s_.dt_s;
    const int panels = stepper_.exact_panels(h);
    const int nodes = 3 * panels;
    if (nominal) stepper_.ensure_exact_nodes(sys, h);
    const Vec q = reduce(sys, k0.x), qd = reduce(sys, k0.v);
    Vec q1, qd1, qdd1;
    Kinematics p;
    for (int j = 0; j < nodes; ++j) {
      const double f = (j / 3 + Stepper::kNode[j % 3]) / panels;  // fraction of the step
      if (nominal) Stepper::exact_apply(sys, sys.exact_nodes[j], sys.fr, q, qd, ag0, ag1, h, f * h, q1, qd1, qdd1);
      else if (stepper_.series_rate() * f * h <= 1.0)
        Stepper::exact_series(sys, sys.fr, q, qd, ag0, ag0 + (ag1 - ag0) * f, f * h, q1, qd1, qdd1);
      else Stepper::exact_apply(sys, Stepper::augmented_exp(sys, f * h), sys.fr, q, qd, ag0, ag1, h, f * h, q1, qd1, qdd1);
      expand(sys, q1, qd1, qdd1, p);
      const double w = Stepper::kWeight[j % 3] * h / panels;
      const double ag = ag0 + (ag1 - ag0) * f;
      energy_.input_J += w * input_power(p.v, ag);
      energy_.damping_J += w * dashpot_power(mask, p.v);
      energy_.equivalent_damper_J += w * damper_power(mask, p.v);
    }
    return;
  }
  Vec vm = k0.v + (h / 8.0) * (3.0 * k0.a + k1.a);
  energy_.input_J += h / 6.0 * (input_power(k0.v, ag0) + 4.0 * input_power(vm, 0.5 * (ag0 + ag1)) +
                                input_power(k1.v, ag1));
  energy_.damping_J +=
      h / 6.0 * (dashpot_power(mask, k0.v) + 4.0 * dashpot_power(mask, vm) + dashpot_power(mask, k1.v));
  energy_.equivalent_damper_J +=
      h / 6.0 * (damper_power(mask, k0.v) + 4.0 * damper_power(mask, vm) + damper_power(mask, k1.v));
}

inline void Engine::interior_peak(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t, double h,
                           RunResult& out) {
  if (s_.integrator == model::IntegratorKind::kExact) {
    exact_interior_extreme(mask, k0, k1, t, h, m_.deck, [&](double x, double at) { note_peak(x, at, out); });
    return;
  }
  cubic_peak(k0.x(m_.deck), k0.v(m_.deck), k0.a(m_.deck), k1.a(m_.deck), t, h, out);
}

inline void Engine::note_state(std::uint32_t mask, const Kinematics& k) {
  for (int i = 0; i < n_; ++i) {
    if (i != m_.deck) x_range_[i].note(k.x(i));
    v_range_[i].note(k.v(i));
  }
  for (const Link& l : systems_[mask].rates)
    gap_rate_[l.rate] = std::max(gap_rate_[l.rate], std::abs(pair_u(l.a, l.b, k.v)));
  for (std::size_t p = 0; p < pair_range_.size(); ++p)
    pair_range_[p].note(pair_u(m_.tracked_pairs[p].a, m_.tracked_pairs[p].b, k.x));
}

inline void Engine::note_interior(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t, double h) {
  const bool exact = s_.integrator == model::IntegratorKind::kExact;
  for (int i = 0; i < n_; ++i) {
    v_range_[i].note_hermite(k0.v(i), k0.a(i), k1.v(i), k1.a(i), h);
    if (i == m_.deck) continue;
    Range& x = x_range_[i];
    if (exact) {
      exact_interior_extreme(mask, k0, k1, t, h, i, [&x](double xi, double) { x.note(xi); });
    } else {
      const double a0 = k0.a(i), a1 = k1.a(i);
      x.note_cubic(k0.x(i), k0.v(i), 0.5 * a0, (a1 - a0) / (6.0 * h), h);
    }
  }
  for (const Link& l : systems_[mask].rates) {
    Range r;  // u' on the step: its largest and smallest values
    const double u0 = pair_u(l.a, l.b, k0.v), u1 = pair_u(l.a, l.b, k1.v);
    r.note(u0), r.note(u1);
    r.note_hermite(u0, pair_u(l.a, l.b, k0.a), u1, pair_u(l.a, l.b, k1.a), h);
    gap_rate_[l.rate] = std::max({gap_rate_[l.rate], std::abs(r.max), std::abs(r.min)});
  }
  for (std::size_t p = 0; p < pair_range_.size(); ++p) {
    const int a = m_.tracked_pairs[p].a, b = m_.tracked_pairs[p].b;
    Range& u = pair_range_[p];
    if (exact) {
      exact_interior_extreme_of(mask, k0, k1, t, h, [a, b](const Vec& y) { return pair_u(a, b, y); },
                                [&u](double ui, double) { u.note(ui); });
    } else {
      const double a0 = pair_u(a, b, k0.a), a1 = pair_u(a, b, k1.a);
      u.note_cubic(pair_u(a, b, k0.x), pair_u(a, b, k0.v), 0.5 * a0, (a1 - a0) / (6.0 * h), h);
    }
  }
}

inline void Engine::cubic_peak(double x0, double v0, double a0, double a1, double t, double h, RunResult& out) const {
  DeckExtremes e(out);
  e.note_cubic(x0, v0, a0, a1, t, h);
  e.to(out);
}

}  // namespace bridgepound::integrate::detail
