#pragma once
/// The one-dof recurrence kernel of models 1 and 3 (docs/theory.md §5b), `kernel_one_dof`: included by kernels.cpp only (one translation unit with the kernels' dispatch,
/// compiled under -ffp-contract=off like the whole package).

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine.hpp"
#include "exact_extreme.hpp"
#include "lanes.hpp"
#include "ledger.hpp"

namespace bridgepound::integrate::detail {

/// A compression-only damper's switching function: min or max of a (its value av) and b.
[[gnu::always_inline]] inline double one_dof_combine(const FastSwitch& sw, double av, double x1, double v1, double a1,
                                                     double ag) {
  const Form& b = sw.b;
  double bv = b.g0 + b.w_ag * ag;
  bv += b.w[0] * x1, bv += b.w[1] * v1, bv += b.w[2] * a1;
  return sw.combine == FastSwitch::Combine::kMin ? std::min(av, bv) : std::max(av, bv);
}

/// (input, dashpot) power at a velocity: (-(m v) ag, (c v) v), pw = (m, c).
[[gnu::always_inline]] inline Pair one_dof_power(Pair pw, double v, double ag) { return pw * Pair{v, v} * Pair{-ag, v}; }

/// The exact integrator's ledger of a step from (x, v) at its Gauss nodes into
/// e = (input, dashpot) and e_damp, node by node.
template <bool Damp>
[[gnu::always_inline]] inline void one_dof_gauss_ledger(const Recurrence& f, Pair pw, double damp, double x, double v,
                                                        double ag0, double ag1, Pair& e, double& e_damp) {
  for (int nd = 0; nd < f.nodes; ++nd) {
    const auto& mv = f.node_v[nd];
    double vn = mv[3][0] * ag0 + mv[4][0] * ag1 + mv[5][0];
    vn += mv[0][0] * x, vn += mv[1][0] * v;
    const Pair pn = one_dof_power(pw, vn, ag0 + (ag1 - ag0) * f.node_frac[nd]);
    const double wn = f.node_weight[nd];
    e += wn * pn;
    if constexpr (Damp) e_damp += wn * (damp * vn * vn);
  }
}

/// The same for one panel (three nodes), its maps in locals: nodes 0 and 1 as a pair,
/// node 2 alone, the sums in node order.
struct OneDofNodes {
  Pair n01[6] = {}, frac01 = {}, w01 = {};
  double n2[6] = {}, frac2 = 0.0, w2 = 0.0;
  OneDofNodes() = default;
  explicit OneDofNodes(const Recurrence& f) {
    for (int c = 0; c < 6; ++c) n01[c] = Pair{f.node_v[0][c][0], f.node_v[1][c][0]}, n2[c] = f.node_v[2][c][0];
    frac01 = Pair{f.node_frac[0], f.node_frac[1]}, frac2 = f.node_frac[2];
    w01 = Pair{f.node_weight[0], f.node_weight[1]}, w2 = f.node_weight[2];
  }
  template <bool Damp>
  [[gnu::always_inline]] void ledger(const Recurrence& f, Pair pw, double damp, double x, double v, double ag0,
                                     double ag1, Pair& e, double& e_damp) const {
    Pair vn = n01[3] * ag0 + n01[4] * ag1 + n01[5];
    vn += n01[0] * x, vn += n01[1] * v;
    double vn2 = n2[3] * ag0 + n2[4] * ag1 + n2[5];
    vn2 += n2[0] * x, vn2 += n2[1] * v;
    const double dag = ag1 - ag0;
    const Pair agn = ag0 + dag * frac01;
    const Pair in = (f.mr[0] * vn) * -agn, dash = (f.dash[0] * vn) * vn;
    const Pair win = w01 * in, wdash = w01 * dash;
    e += Pair{win[0], wdash[0]};
    e += Pair{win[1], wdash[1]};
    e += w2 * one_dof_power(pw, vn2, ag0 + dag * frac2);
    if constexpr (Damp) {
      e_damp += w01[0] * (damp * vn[0] * vn[0]);
      e_damp += w01[1] * (damp * vn[1] * vn[1]);
      e_damp += w2 * (damp * vn2 * vn2);
    }
  }
};

/// kernel_general for one reduced dof and two displacement switches (models 1 and 3, every
/// integrator): the same arithmetic, with (x, v), the two switches and
/// the (input, dashpot) powers as pairs in SSE2 registers (GCC/Clang vector extensions:
/// each lane's operations are the scalar ones, in the same order) and every coefficient
/// in a local, so the loop neither reloads the recurrence through `f` nor spills it.
/// Combine: a switch is a compression-only damper's min/max with a second form (model 3's
/// closed gap); Damp: an engaged damper's power enters the ledger; Exact: the exact
/// integrator (its step does not read a; the ledger at its Gauss nodes).
template <bool Exact, bool Combine, bool Damp, bool Track>
long Engine::kernel_one_dof(const Recurrence& f, int m, std::uint32_t mask, Kinematics& k, double& t, long n, long n_end,
                           RunResult& out) {
  using d2 = Pair;
  const StateSystem& sys = systems_[mask];
  const double hf = s_.dt_s, h = m * hf;
  const double h6 = h / 6.0, h8 = h / 8.0, hh8 = 0.125 * h * h;
  const bool history = s_.record_history;
  const long stride = s_.output_stride;
  const int i0 = sys.master[0];
  d2 xv = {k.x(i0), k.v(i0)};
  double a = k.a(i0);
  // (x1, v1) = c + b0 ag0 + b1 ag1 + A (x, v, a) by pairs of rows; a1 likewise, alone.
  const d2 c_xv = {f.c[0], f.c[1]}, b0_xv = {f.b0[0], f.b0[1]}, b1_xv = {f.b1[0], f.b1[1]};
  const d2 ax_xv = {f.At[0][0], f.At[0][1]}, av_xv = {f.At[1][0], f.At[1][1]}, aa_xv = {f.At[2][0], f.At[2][1]};
  const double c_a = f.c[2], b0_a = f.b0[2], b1_a = f.b1[2], ax_a = f.At[0][2], av_a = f.At[1][2], aa_a = f.At[2][2];
  // The two switches: a = g + w x (a displacement), and for a damper also b, a general form.
  const FastSwitch &s0 = f.sw[0], &s1 = f.sw[1];
  const d2 sw_g = {s0.a.g0, s1.a.g0}, sw_w = {s0.a.w[0], s1.a.w[0]}, sw_clear = {s0.clear, s1.clear};
  const d2 sw_wabs = {std::abs(s0.a.w[0]), std::abs(s1.a.w[0])};
  const bool combine0 = s0.combine != FastSwitch::Combine::kNone, combine1 = s1.combine != FastSwitch::Combine::kNone;
  auto switches = [&](d2 xv1, double a1, double ag) {
    d2 g = sw_g + sw_w * d2{xv1[0], xv1[0]};
    if constexpr (Combine) {
      if (combine0) g[0] = one_dof_combine(s0, g[0], xv1[0], xv1[1], a1, ag);
      if (combine1) g[1] = one_dof_combine(s1, g[1], xv1[0], xv1[1], a1, ag);
    }
    return g;
  };
  // (input, dashpot) power at a velocity: (-(m v) ag, (c v) v).
  const d2 pw = {f.mr[0], f.dash[0]};
  auto power = [&](double v, double ag) { return one_dof_power(pw, v, ag); };
  const double damp = f.D[0][0];
  const double deck_off = f.deck_off;
  // Stored energy e0 + (l + qxx x) x + qvv v v, the two terms as a pair.
  const d2 q_lin = {f.l[0], 0.0}, q_sq = {f.Q[0][0], f.Q[1][1]};
  const double e0 = f.e0;
  // The exact integrator's Gauss nodes (one panel: three) for its ledger.
  const bool three_nodes = Exact && f.nodes == 3;
  OneDofNodes nodes;
  if (three_nodes) nodes = OneDofNodes(f);
  const long n_start = n;
  double ag0 = ag_(t);
  long grid_left = 0;  // the record on the kernel's step grid: grid_from
  const double* grid = nullptr;
  d2 sw0 = switches(xv, a, ag0), cw0 = sw_wabs * std::abs(a);
  d2 p0 = power(xv[1], ag0);
  double damp0 = Damp ? damp * xv[1] * xv[1] : 0.0;
  d2 e = {energy_.input_J, energy_.damping_J};
  double e_damp = energy_.equivalent_damper_J;
  const double fixed = energy_.initial_J - energy_.impact_dissipated_J - energy_.plastic_J;
  // (max |input|, max |residual|)
  d2 max_in_res = {out.max_abs_input_J, max_residual_};
  DeckExtremes ext(out);
  Range q_range, v_range;  // Track: the run's q and q' (the deck's x: ext)
  if constexpr (Track) kernel_ranges_start(mask, f, 1, &v_range, nullptr, true);
  auto write_back = [&](bool for_record) {
    const double z[3] = {xv[0], xv[1], a};
    kernel_write_back(mask, 1, z, e[0], e[1], e_damp, max_in_res[1], max_in_res[0], k, out, for_record);
  };
  for (; n + m <= n_end; n += m) {
    // (The step's end time, where needed: t1 = (n + m) hf.)
    if (grid_left == 0) grid = grid_from(n + m, m, n_end, grid_left);
    const double ag1 = *grid++;
    --grid_left;
    const double x = xv[0], v = xv[1];
    d2 xv1 = c_xv + b0_xv * ag0 + b1_xv * ag1;
    double a1 = c_a + b0_a * ag0 + b1_a * ag1;
    xv1 += ax_xv * x, a1 += ax_a * x;
    xv1 += av_xv * v, a1 += av_a * v;
    if constexpr (!Exact) xv1 += aa_xv * a, a1 += aa_a * a;
    const d2 sw1 = switches(xv1, a1, ag1), cw1 = sw_wabs * std::abs(a1);
    // Clear at the end, and inside: |g''| <= max(|g''(0)|, |g''(h)|) (linear acceleration).
    const d2 margin = (sw0 < sw1 ? sw0 : sw1) - hh8 * (cw0 > cw1 ? cw0 : cw1) - sw_clear;
    const double x1 = xv1[0], v1 = xv1[1], xd = x1 + deck_off;
    if (!(margin[0] > 0.0) || !(margin[1] > 0.0) || !(std::abs(xd) <= std::numeric_limits<double>::max())) break;

    const d2 p1 = power(v1, ag1);
    const double damp1 = Damp ? damp * v1 * v1 : 0.0;
    if constexpr (!Exact) {
      const double vm = v + h8 * (3.0 * a + a1);
      const d2 pm = power(vm, 0.5 * (ag0 + ag1));
      e += h6 * (p0 + 4.0 * pm + p1);
      if constexpr (Damp) e_damp += h6 * (damp0 + 4.0 * (damp * vm * vm) + damp1);
      if (!(v * v1 > 0.0 && std::min(std::abs(v), std::abs(v1)) > h8 * std::abs(a1 - a)))
        ext.note_cubic(x + deck_off, v, a, a1, static_cast<double>(n + m) * hf - h, h);
    } else if (three_nodes) {
      nodes.ledger<Damp>(f, pw, damp, x, v, ag0, ag1, e, e_damp);
    } else {
      one_dof_gauss_ledger<Damp>(f, pw, damp, x, v, ag0, ag1, e, e_damp);
    }
    if constexpr (Exact) {
      if (v * v1 < 0.0) {
        const double z0[3] = {x, v, a}, z1[3] = {x1, v1, a1};
        kernel_interior_peak(mask, 1, z0, z1, static_cast<double>(n + m) * hf - h, h, ext, out);
      }
    }
    ext.note(xd, static_cast<double>(n + m) * hf);
    if constexpr (Track) {
      q_range.note(x1), v_range.note(v1);
      v_range.note_hermite(v, a, v1, a1, h);
      if constexpr (!Exact) q_range.note_cubic(x, v, 0.5 * a, (a1 - a) / (6.0 * h), h);
    }
    const d2 sq = (q_lin + q_sq * xv1) * xv1;
    const double stored = e0 + (sq[0] + sq[1]);
    const double residual = fixed + e[0] - (stored + e[1] + e_damp);
    max_in_res = max_lanes(max_in_res, abs_lanes(d2{e[0], residual}));
    xv = xv1, a = a1;
    sw0 = sw1, cw0 = cw1, p0 = p1, damp0 = damp1;
    ag0 = ag1;
    if (history && (n + m) % stride == 0) {
      t = static_cast<double>(n + m) * hf;
      write_back(true);
      record(k, t, out);
    }
  }
  if (n > n_start) t = static_cast<double>(n) * hf;
  write_back(false);
  ext.to(out);
  if constexpr (Track) {
    // (The group's only dof is the deck: the one-dof kernel runs models 1 and 3.)
    Range gaps[kFastMaxSwitches];
    for (int i = 0; i < f.ngap; ++i) gaps[i].note(std::abs(f.gap_w[i][0]) * std::max(std::abs(v_range.max), std::abs(v_range.min)));
    merge_kernel_ranges(mask, &q_range, &v_range, gaps, f);
  }
  return n;
}

}  // namespace bridgepound::integrate::detail
