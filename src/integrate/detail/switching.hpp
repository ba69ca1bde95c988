#pragma once
/// The switching functions of the contact states (docs/theory.md §5): each switch bit's
/// function in its bit's state, >= 0 (to its tolerance) while the state holds; its cubic on
/// a step (first guesses, and dips inside a step both ends miss); its rounding; and a
/// crossing handed to the element's rule. Inline: event location evaluates them at every
/// probe (general_step.cpp).

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine.hpp"

namespace bridgepound::integrate::detail {

inline double Engine::switch_value(std::uint32_t mask, int i, const Kinematics& k, double t) const {
  const SwitchForm& f = form(mask, i);
  switch (f.shape) {
    case SwitchShape::kStretch: {
      double e = pair_u(f.a, f.b, k.x);
      if (f.has_g) e -= form_g(f);
      return f.sign > 0.0 ? e : -e;
    }
    case SwitchShape::kDamperForce: {
      const double u = pair_u(f.a, f.b, k.x) - form_g(f), ud = pair_u(f.a, f.b, k.v);
      const double force = f.damper_without_spring ? (f.damped ? ud : 0.0) : u + f.c_over_k_s * ud;
      const double e = std::min(u, force);
      return f.sign > 0.0 ? e : -e;
    }
    case SwitchShape::kSeparation:
      return form_g(f) - pair_u(f.a, f.b, k.x);
    case SwitchShape::kContactForce:
      return contact_force(mask, k, t, low_.switches[i].element);
    case SwitchShape::kRate: {
      const double r = pair_u(f.a, f.b, k.v);
      return f.sign > 0.0 ? r : -r;
    }
  }
  return 0.0;
}

inline double Engine::contact_force_with(std::uint32_t mask, const Kinematics& k, double ag, int e) const {
  const StateSystem& sys = systems_[mask];
  // residual r = M a + C v + K x - f + M 1 a_g = G lambda, G columns e_b - e_a.
  Vec res = sys.C.lazyProduct(k.v) + sys.K.lazyProduct(k.x) - sys.f;
  for (int i = 0; i < n_; ++i) res(i) += mass_(i) * (k.a(i) + ag);
  const Constraint* stuck[kMaxDof];
  int ns = 0;
  int self = -1;
  for (std::size_t j = 0; j < low_.elements.size(); ++j) {
    const LoweredElement& el = low_.elements[j];
    for (const Constraint& c : el.constraints[el.state(mask)]) {
      if (static_cast<int>(j) == e) self = ns;
      stuck[ns++] = &c;
    }
  }
  if (ns == 1) {
    // One stuck pair: G = e_b - e_a, G^T G = 2 (a pair joins two distinct dofs).
    const Constraint& p = *stuck[0];
    return 0.5 * (res(p.b) - res(p.a));
  }
  Mat G = Mat::Zero(n_, ns);
  for (int j = 0; j < ns; ++j) {
    G(stuck[j]->a, j) -= 1.0;
    G(stuck[j]->b, j) += 1.0;
  }
  const Mat gtg = G.transpose() * G;
  const Vec lambda = gtg.ldlt().solve(G.transpose() * res);
  return lambda(self);
}

inline double Engine::switch_noise(std::uint32_t mask, int i, const Kinematics& k0, const Kinematics& k1) const {
  // 4 eps times the magnitudes the function is the difference of (positions, and a
  // compression-only damper's velocity term); none known for a stuck pair's contact force.
  const SwitchForm& f = form(mask, i);
  constexpr double kEps4 = 4.0 * std::numeric_limits<double>::epsilon();
  auto size = [](const Vec& y, int a, int b) {
    return (a != kGround ? std::abs(y(a)) : 0.0) + (b != kGround ? std::abs(y(b)) : 0.0);
  };
  auto pair = [&](int a, int b, double gap) {
    return kEps4 * (std::max(size(k0.x, a, b), size(k1.x, a, b)) + std::abs(gap));
  };
  switch (f.shape) {
    case SwitchShape::kStretch:
    case SwitchShape::kSeparation:
      return pair(f.a, f.b, f.has_g ? form_g(f) : 0.0);
    case SwitchShape::kDamperForce: {
      // min(u, u + (c/k) u'), or min(u, u') for a damper without a spring.
      double noise = pair(f.a, f.b, form_g(f));
      const double w = !f.damper_without_spring ? f.c_over_k_s : f.damped ? 1.0 : 0.0;
      noise += kEps4 * w * std::max(size(k0.v, f.a, f.b), size(k1.v, f.a, f.b));
      return noise;
    }
    case SwitchShape::kContactForce:
      return 0.0;
    case SwitchShape::kRate:
      return kEps4 * std::max(size(k0.v, f.a, f.b), size(k1.v, f.a, f.b));
  }
  return 0.0;
}

inline bool Engine::switch_cubic(std::uint32_t mask, int i, const Kinematics& k0, const Kinematics& k1, double h,
                          double g[4], bool stretch) const {
  double c[kMaxDof] = {};  // (fixed length: zeroed by a few stores, not a call)
  const SwitchForm& f = form(mask, i);
  switch (f.shape) {
    case SwitchShape::kDamperForce:
      if (!stretch) return false;
      [[fallthrough]];
    case SwitchShape::kStretch:
      if (f.a != kGround) c[f.a] += f.sign;
      if (f.b != kGround) c[f.b] -= f.sign;
      break;
    case SwitchShape::kSeparation:
      if (f.a != kGround) c[f.a] -= 1.0;
      if (f.b != kGround) c[f.b] += 1.0;
      break;
    case SwitchShape::kContactForce:
      return false;
    case SwitchShape::kRate: {
      // s u' on the step: quadratic, u'(s) = u0' + u0'' s + (u1'' - u0'') s^2 / (2h).
      const double a0 = pair_u(f.a, f.b, k0.a), a1 = pair_u(f.a, f.b, k1.a);
      g[0] = switch_value(mask, i, k0, 0.0), g[1] = f.sign * a0, g[2] = f.sign * (a1 - a0) / (2.0 * h), g[3] = 0.0;
      return true;
    }
  }
  double g1 = 0.0, g2 = 0.0, g3 = 0.0;
  for (int j = 0; j < n_; ++j) {
    g1 += c[j] * k0.v(j);
    g2 += c[j] * 0.5 * k0.a(j);
    g3 += c[j] * (k1.a(j) - k0.a(j)) / (6.0 * h);
  }
  g[0] = switch_value(mask, i, k0, 0.0), g[1] = g1, g[2] = g2, g[3] = g3;
  return true;
}

inline bool Engine::interior_dip(std::uint32_t mask, int i, const Kinematics& k0, const Kinematics& k1, double h,
                          double& at) const {
  // Switching functions that are linear in the displacements follow the step's cubic
  // interpolant, g(s) = g0 + g1 s + g2 s^2 + g3 s^3; a minimum below -tol inside the step
  // is a crossing that both step ends miss (a gap that closes and opens within one step).
  double g[4];
  if (!switch_cubic(mask, i, k0, k1, h, g)) return false;
  const double g0 = g[0], g1 = g[1], g2 = g[2], g3 = g[3];
  const double tol = tolerance(mask, i);
  // |g(s) - g0| <= h |g1| + h^2 |g2| + h^3 |g3|: where that reach (with a margin far above
  // the rounding of g's evaluation) cannot take g below -tol, no stationary point can.
  const double reach = h * (std::abs(g1) + h * (std::abs(g2) + h * std::abs(g3)));
  if (g0 - reach - 1e-12 * (std::abs(g0) + reach) >= -tol) return false;
  // Stationary points: 3 g3 s^2 + 2 g2 s + g1 = 0.
  double roots[2];
  const int nr = quadratic_roots(3.0 * g3, 2.0 * g2, g1, h, roots);
  for (int r = 0; r < nr; ++r) {
    const double s = roots[r];
    if (!(s > 0.0 && s < h)) continue;
    if (g0 + s * (g1 + s * (g2 + s * g3)) < -tol) {
      at = s;
      return true;
    }
  }
  return false;
}

inline void Engine::apply_switch(std::uint32_t& mask, int i, Kinematics& k, double t, RunResult& out) {
  low_.switches[static_cast<std::size_t>(i)].cross(*this, i, mask, k, t, out);
  system(mask);  // (assembled on first visit; loads current after an offset moved)
}

}  // namespace bridgepound::integrate::detail
