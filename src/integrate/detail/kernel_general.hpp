#pragma once
/// The general recurrence kernel (docs/theory.md §5b), `kernel_general`, and its pieces:
/// included by kernels.cpp only (one translation unit with the kernels' dispatch, compiled
/// under -ffp-contract=off like the whole package).

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine.hpp"
#include "ledger.hpp"

namespace bridgepound::integrate::detail {

/// A kernel step's arithmetic on the reduced state y = (q, q', q''), in kernel_general's
/// order (kernel_one_dof and the lanes repeat it operation for operation).
namespace kernel {

/// An affine form of (y, a_g).
template <int R>
[[gnu::always_inline]] inline double form_value(const Form& form, const double* z, double ag) {
  double g = form.g0 + form.w_ag * ag;
  for (int j = 0; j < 3 * R; ++j) g += form.w[j] * z[j];
  return g;
}

/// A switching function's value: a displacement's as (w_0 q_0 + w_1 q_1) + w_2 q_2, then g0
/// (kernel_lanes' order); min or max of two forms for a compression-only damper.
template <int R>
[[gnu::always_inline]] inline double switch_value(const FastSwitch& s, const double* z, double ag) {
  double a;
  if (s.dip) {
    a = s.a.w[0] * z[0];
    for (int j = 1; j < R; ++j) a += s.a.w[j] * z[j];
    a += s.a.g0;
  } else {
    a = form_value<R>(s.a, z, ag);
  }
  if (s.combine == FastSwitch::Combine::kNone) return a;
  const double b = form_value<R>(s.b, z, ag);
  return s.combine == FastSwitch::Combine::kMin ? std::min(a, b) : std::max(a, b);
}

/// |w . q''|: a displacement's switching function's second derivative.
template <int R>
[[gnu::always_inline]] inline double curvature(const FastSwitch& s, const double* z) {
  double c = 0.0;
  for (int j = 0; j < R; ++j) c += s.a.w[j] * z[2 * R + j];
  return std::abs(c);
}

/// A rate's switching function's derivative w . q'' (signed).
template <int R>
[[gnu::always_inline]] inline double rate_derivative(const FastSwitch& s, const double* z) {
  double c = 0.0;
  for (int j = 0; j < R; ++j) c += s.a.w[R + j] * z[2 * R + j];
  return c;
}

/// Input, dashpot and damper powers at the reduced velocity v.
struct Power {
  double input, dash, damp;
};
template <int R>
[[gnu::always_inline]] inline Power power(const Recurrence& f, const double* v, double ag) {
  Power p{0.0, 0.0, 0.0};
  double mv = 0.0;
  for (int j = 0; j < R; ++j) mv += f.mr[j] * v[j], p.dash += f.dash[j] * v[j] * v[j];
  p.input = -mv * ag;
  if (f.has_coupled_dashpots)
    for (int i = 0; i < R; ++i) {
      double row = 0.0;
      for (int j = 0; j < R; ++j) row += f.Dd[i][j] * v[j];
      p.dash += row * v[i];
    }
  if (f.has_dampers)
    for (int i = 0; i < R; ++i) {
      double row = 0.0;
      for (int j = 0; j < R; ++j) row += f.D[i][j] * v[j];
      p.damp += row * v[i];
    }
  return p;
}

/// The constant forces' potential pf . q (their work since the kernel's start, less pf . q_start).
template <int R>
[[gnu::always_inline]] inline double force_potential(const Recurrence& f, const double* z) {
  double p = 0.0;
  for (int j = 0; j < R; ++j) p += f.pf[j] * z[j];
  return p;
}

/// y1 = c + b0 a_g0 + b1 a_g1 + A y (the exact step does not depend on q'': its columns of A
/// are zero and skipped; a decoupled state's zero products are skipped, the sums in order).
template <int R, bool Exact>
[[gnu::always_inline]] inline void step(const Recurrence& f, const double* y, double ag0, double ag1, double* y1) {
  constexpr int N = 3 * R;
  for (int i = 0; i < N; ++i) y1[i] = f.c[i] + f.b0[i] * ag0 + f.b1[i] * ag1;
  if (R > 1 && f.decoupled) {
    for (int j = 0; j < (Exact ? 2 * R : N); ++j)
      for (int i = j % R; i < N; i += R) y1[i] += f.At[j][i] * y[j];
  } else {
    for (int j = 0; j < (Exact ? 2 * R : N); ++j)
      for (int i = 0; i < N; ++i) y1[i] += f.At[j][i] * y[j];
  }
}

/// The exact integrator's ledger of a step from y: the powers at its Gauss nodes.
template <int R>
[[gnu::always_inline]] inline void gauss_ledger(const Recurrence& f, const double* y, double ag0, double ag1,
                                                double& e_in, double& e_dash, double& e_damp) {
  constexpr int N = 3 * R;
  for (int nd = 0; nd < f.nodes; ++nd) {
    const auto& m = f.node_v[nd];
    double v[R];
    for (int j = 0; j < R; ++j) v[j] = m[N][j] * ag0 + m[N + 1][j] * ag1 + m[N + 2][j];
    if (R > 1 && f.decoupled) {
      for (int i = 0; i < 2 * R; ++i) v[i % R] += m[i][i % R] * y[i];
    } else {
      for (int i = 0; i < 2 * R; ++i)
        for (int j = 0; j < R; ++j) v[j] += m[i][j] * y[i];
    }
    const Power pn = power<R>(f, v, ag0 + (ag1 - ag0) * f.node_frac[nd]);
    e_in += f.node_weight[nd] * pn.input;
    e_dash += f.node_weight[nd] * pn.dash;
    e_damp += f.node_weight[nd] * pn.damp;
  }
}

/// Kinetic (diagonal in q') plus strain energy (q's block of Q, diagonal in model 2).
template <int R>
[[gnu::always_inline]] inline double stored_energy(const Recurrence& f, const double* y1) {
  double stored = f.e0;
  for (int i = 0; i < R; ++i) {
    double row = f.l[i];
    if (f.strain_diagonal) {
      row += f.Q[i][i] * y1[i];
    } else {
      for (int j = 0; j < R; ++j) row += f.Q[i][j] * y1[j];
    }
    stored += row * y1[i] + f.Q[R + i][R + i] * y1[R + i] * y1[R + i];
  }
  return stored;
}

}  // namespace kernel

/// Nominal steps of one contact state by its recurrence, from step n while every
/// switching function stays clear of its boundary (with a bound on the step's cubic for
/// displacements), so no event can fall inside; returns the first step it did not take,
/// which the general step then takes with event location. The energy ledger and the
/// deck's extremes are those of the general step (Simpson on the step's interpolant, or
/// the exact integrator's Gauss nodes). Fixed sizes, no allocation, no call per step.
template <int R, int S, bool E, bool Rate>
long Engine::kernel_general(const Recurrence& f, int m, std::uint32_t mask, Kinematics& k, double& t, long n, long n_end,
                      RunResult& out) {
  constexpr int N = 3 * R;
  constexpr bool exact = E;  // the exact integrator (Gauss-node ledger), else Simpson
  const StateSystem& sys = systems_[mask];
  const double hf = s_.dt_s;   // the engine's (sub-)step
  const double h = m * hf;     // this kernel's step: m of them (f is the recurrence for h)
  const double h6 = h / 6.0, h8 = h / 8.0, hh8 = 0.125 * h * h;  // the loop's constants, once
  const bool history = s_.record_history;
  const long stride = s_.output_stride;
  const int nsw = S >= 0 ? S : f.nsw;
  double y[N];
  for (int j = 0; j < R; ++j) {
    const int i = sys.master[j];
    y[j] = k.x(i), y[R + j] = k.v(i), y[2 * R + j] = k.a(i);
  }
  auto value = [](const FastSwitch& s, const double* z, double ag) { return kernel::switch_value<R>(s, z, ag); };
  double ag0 = ag_(t);
  long grid_left = 0;  // the record on the kernel's step grid: grid_from
  const double* grid = nullptr;
  // Switching values and their second derivatives w . q'' at the step's start and end.
  // (Fixed-length copies rather than swapped pointers, so they can stay in registers.)
  constexpr int kCopy = S >= 0 ? S : kFastMaxSwitches;
  double g0[kFastMaxSwitches] = {}, g1[kFastMaxSwitches] = {}, c0[kFastMaxSwitches] = {}, c1[kFastMaxSwitches] = {};
  auto curvature = [](const FastSwitch& s, const double* z) { return kernel::curvature<R>(s, z); };
  auto rate_derivative = [](const FastSwitch& s, const double* z) { return kernel::rate_derivative<R>(s, z); };
  for (int i = 0; i < nsw; ++i) g0[i] = value(f.sw[i], y, ag0), c0[i] = curvature(f.sw[i], y);
  if constexpr (Rate)
    for (int i = 0; i < nsw; ++i)
      if (f.sw[i].rate) c0[i] = rate_derivative(f.sw[i], y);
  using kernel::Power;
  auto power = [&f](const double* v, double ag) { return kernel::power<R>(f, v, ag); };
  double e_in = energy_.input_J, e_dash = energy_.damping_J, e_damp = energy_.equivalent_damper_J;
  double fixed = energy_.initial_J - energy_.impact_dissipated_J - energy_.plastic_J;
  // Constant forces: their work pf . (q - q_start) as a potential (pf is in f.l), so the
  // balance carries pf . q_start here; plastic_J is written back from q.
  const double plastic0 = energy_.plastic_J;
  auto force_potential = [&f](const double* z) { return kernel::force_potential<R>(f, z); };
  double potential0 = 0.0;
  if constexpr (Rate) potential0 = force_potential(y), fixed += potential0;
  double max_res = max_residual_, max_in = out.max_abs_input_J;
  DeckExtremes ext(out);
  auto note = [&](double x, double at) { ext.note(x, at); };
  // track_extremes: each reduced dof's q and q', each engaged gap's rate, over this run.
  const bool every_extreme = track_all_;
  Range q_range[R], v_range[R], gap_range[kFastMaxSwitches];
  if (every_extreme) kernel_ranges_start(mask, f, R, v_range, gap_range, false);
  Power p0 = power(y + R, ag0);
  auto write_back = [&](bool for_record) {
    kernel_write_back(mask, R, y, e_in, e_dash, e_damp, max_res, max_in, k, out, for_record);
    if constexpr (Rate) energy_.plastic_J = plastic0 + (force_potential(y) - potential0);
  };
  for (; n + m <= n_end; n += m) {
    const double t1 = static_cast<double>(n + m) * hf;
    if (grid_left == 0) grid = grid_from(n + m, m, n_end, grid_left);
    const double ag1 = *grid++;
    --grid_left;
    double y1[N];
    kernel::step<R, exact>(f, y, ag0, ag1, y1);
    bool clear = true;
    for (int i = 0; i < nsw; ++i) {
      // Clear at the end, and for a displacement also inside: |g''| <= max(|g''(0)|,
      // |g''(h)|) (linear acceleration), so g stays above its chord less |g''| h^2 / 8.
      const FastSwitch& s = f.sw[i];
      g1[i] = value(s, y1, ag1);
      if constexpr (Rate) {
        if (s.rate) {  // u' is quadratic on the step: above its chord less h |du''| / 8
          c1[i] = rate_derivative(s, y1);
          clear &= std::min(g0[i], g1[i]) - h8 * std::abs(c1[i] - c0[i]) > s.clear;
          continue;
        }
      }
      c1[i] = s.dip ? curvature(s, y1) : 0.0;
      clear &= std::min(g0[i], g1[i]) - hh8 * std::max(c0[i], c1[i]) > s.clear;
    }
    const double xd = y1[f.deck] + f.deck_off;
    if (!clear || !(std::abs(xd) <= std::numeric_limits<double>::max())) break;

    Power p1 = power(y1 + R, ag1);
    if constexpr (!exact) {
      double vm[R];
      for (int j = 0; j < R; ++j) vm[j] = y[R + j] + h8 * (3.0 * y[2 * R + j] + y1[2 * R + j]);
      const Power pm = power(vm, 0.5 * (ag0 + ag1));
      e_in += h6 * (p0.input + 4.0 * pm.input + p1.input);
      e_dash += h6 * (p0.dash + 4.0 * pm.dash + p1.dash);
      e_damp += h6 * (p0.damp + 4.0 * pm.damp + p1.damp);
      // The deck's extremes inside the step, on the cubic: only where its velocity can vanish.
      const double v0 = y[R + f.deck], v1 = y1[R + f.deck];
      const double a0 = y[2 * R + f.deck], a1 = y1[2 * R + f.deck];
      if (!(v0 * v1 > 0.0 && std::min(std::abs(v0), std::abs(v1)) > h8 * std::abs(a1 - a0)))
        ext.note_cubic(y[f.deck] + f.deck_off, v0, a0, a1, t1 - h, h);
    } else {
      kernel::gauss_ledger<R>(f, y, ag0, ag1, e_in, e_dash, e_damp);
      if (y[R + f.deck] * y1[R + f.deck] < 0.0) kernel_interior_peak(mask, R, y, y1, t1 - h, h, ext, out);
    }
    note(xd, t1);
    if (every_extreme) kernel_track_step<R>(mask, f, y, y1, t1 - h, h, q_range, v_range, gap_range);
    const double stored = kernel::stored_energy<R>(f, y1);
    const double residual = fixed + e_in - (stored + e_dash + e_damp);
    max_in = std::max(max_in, std::abs(e_in));
    max_res = std::max(max_res, std::abs(residual));
    for (int i = 0; i < N; ++i) y[i] = y1[i];
    for (int i = 0; i < kCopy; ++i) g0[i] = g1[i], c0[i] = c1[i];
    ag0 = ag1;
    p0 = p1;
    t = t1;
    if (history && (n + m) % stride == 0) {
      write_back(true);
      record(k, t, out);
    }
  }
  write_back(false);
  ext.to(out);
  if (every_extreme) merge_kernel_ranges(mask, q_range, v_range, gap_range, f);
  return n;
}

template <int R>
void Engine::kernel_track_step(std::uint32_t mask, const Recurrence& f, const double* y, const double* y1, double t, double h,
                        Range* q, Range* v, Range* gaps) {
  const bool exact = s_.integrator == model::IntegratorKind::kExact;
  for (int j = 0; j < R; ++j) {
    const double q0 = y[j], v0 = y[R + j], a0 = y[2 * R + j], v1 = y1[R + j], a1 = y1[2 * R + j];
    q[j].note(y1[j]), v[j].note(v1);
    v[j].note_hermite(v0, a0, v1, a1, h);
    if (!exact) {
      q[j].note_cubic(q0, v0, 0.5 * a0, (a1 - a0) / (6.0 * h), h);
    } else if (v0 * v1 < 0.0) {
      // Rare (twice a period): the exact extreme by the general path's Newton steps.
      Kinematics k0, k1;
      expand_reduced(systems_[mask], R, y, k0);
      expand_reduced(systems_[mask], R, y1, k1);
      const int i = systems_[mask].master[j];
      const double off = systems_[mask].s0(i);
      exact_interior_extreme(mask, k0, k1, t, h, i, [&](double x, double) { q[j].note(x - off); });
    }
  }
  for (int g = 0; g < f.ngap; ++g) {
    double u0 = 0.0, ua0 = 0.0, u1 = 0.0, ua1 = 0.0;
    for (int j = 0; j < R; ++j) {
      const double w = f.gap_w[g][j];
      u0 += w * y[R + j], ua0 += w * y[2 * R + j], u1 += w * y1[R + j], ua1 += w * y1[2 * R + j];
    }
    gaps[g].note(u1);
    gaps[g].note_hermite(u0, ua0, u1, ua1, h);
  }
}

}  // namespace bridgepound::integrate::detail
