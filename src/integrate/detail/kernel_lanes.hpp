#pragma once
/// Model 2's lane kernel (docs/theory.md §5b), `kernel_lanes`, and its AVX and AVX-512 builds: included by kernels.cpp only (one translation unit with the kernels' dispatch,
/// compiled under -ffp-contract=off like the whole package).

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine.hpp"
#include "exact_extreme.hpp"
#include "lanes.hpp"
#include "ledger.hpp"

namespace bridgepound::integrate::detail {

/// Pieces of the lane kernel, inlined into its AVX and AVX-512 builds (vectors by
/// reference: a four-wide argument or return by value would change the ABI).
namespace lanes {

/// (input, dashpot) power at the lanes' velocities: (-(sum m v) a_g, sum (c v) v), the
/// pairs (m v, (c v) v) of lanes 0, 1, 2 interleaved from the two products.
template <int R>
[[gnu::always_inline]] inline Pair power(const Lane4& MR, const Lane4& DASH, const Lane4& v, double ag) {
  const Lane4 mv = MR * v, cvv = (DASH * v) * v;
  const Lane4 lo = __builtin_shufflevector(mv, cvv, 0, 4, 2, 6), hi = __builtin_shufflevector(mv, cvv, 1, 5, 3, 7);
  Pair p = Pair{0.0, 0.0} + __builtin_shufflevector(lo, lo, 0, 1);
  p += __builtin_shufflevector(hi, hi, 0, 1);
  if constexpr (R == 3) p += __builtin_shufflevector(lo, lo, 2, 3);
  return p * Pair{-ag, 1.0};
}

/// The exact integrator's ledger of a step from (X, V) into e = (input, dashpot): for one
/// panel the three nodes side by side in the lanes, dof by dof, the sums over the dofs and
/// then over the nodes in kernel_general's order; else node by node with the dofs in lanes.
template <int R>
[[gnu::always_inline]] inline void gauss_ledger(const Recurrence& f, const Lane4& MR, const Lane4& DASH,
                                                const Lane4& X, const Lane4& V, double ag0, double ag1, Pair& e) {
  const LaneForm& L = f.lanes;
  const double dag = ag1 - ag0;
  if (f.nodes == 3) {
    const Lane4 agn = ag0 + dag * L.node_frac;
    Lane4 mv = {}, cvv = {};
    for (int j = 0; j < R; ++j) {
      const Lane4(&M)[5] = L.ND[j];
      Lane4 vn = M[0] * ag0 + M[1] * ag1 + M[2];
      vn += M[3] * X[j];
      vn += M[4] * V[j];
      mv += L.pw[j][0] * vn;
      cvv += (L.pw[j][1] * vn) * vn;
    }
    const Lane4 w_in = L.node_weight * (-mv * agn), w_dash = L.node_weight * cvv;
    e += __builtin_shufflevector(w_in, w_dash, 0, 4);
    e += __builtin_shufflevector(w_in, w_dash, 1, 5);
    e += __builtin_shufflevector(w_in, w_dash, 2, 6);
    return;
  }
  for (int nd = 0; nd < f.nodes; ++nd) {
    const Lane4(&M)[5] = L.NM[nd];
    Lane4 VN = M[0] * ag0 + M[1] * ag1 + M[2];
    VN += M[3] * X;
    VN += M[4] * V;
    e += f.node_weight[nd] * power<R>(MR, DASH, VN, ag0 + dag * f.node_frac[nd]);
  }
}

}  // namespace lanes

/// kernel_general for a decoupled state of two or three reduced dofs with two displacement
/// switches and no damper (model 2 between impacts), for CPUs with AVX: the dofs advance
/// side by side in the lanes of a four-wide vector (f.lanes). Each lane's operations are
/// kernel_general's for that dof, in the same order, the sums over the dofs in kernel_general's order,
/// and no FMA: the results are kernel_general's to the last bit, which is what runs without AVX
/// (there a four-wide operation would be two, and kernel_general is faster).
template <int R, bool Exact, int Deck>
[[gnu::always_inline]] inline long Engine::kernel_lanes(const Recurrence& f, int m, std::uint32_t mask, Kinematics& k,
                                                          double& t, long n, long n_end, RunResult& out) {
  using d4 = Lane4;
  using d2 = Pair;
  constexpr int N = 3 * R;
  const LaneForm& L = f.lanes;
  const StateSystem& sys = systems_[mask];
  const double hf = s_.dt_s, h = m * hf;
  const double h6 = h / 6.0, h8 = h / 8.0, hh8 = 0.125 * h * h;
  const bool history = s_.record_history;
  const long stride = s_.output_stride;
  const long n_start = n;
  d4 X = {}, V = {}, A = {};
  for (int l = 0; l < R; ++l) {
    const int i = sys.master[l];
    X[l] = k.x(i), V[l] = k.v(i), A[l] = k.a(i);
  }
  const d2 sw_clear = {f.sw[0].clear, f.sw[1].clear};
  d4 W0 = {}, W1 = {};  // the two switches' weights by lane
  for (int l = 0; l < R; ++l) W0[l] = L.sw_w[l][0], W1[l] = L.sw_w[l][1];
  const d4 G = {f.sw[0].a.g0, f.sw[1].a.g0, 0.0, 0.0};
  using Mask4 = long long __attribute__((vector_size(32)));
  const Mask4 abs_hi = {-1, -1, 0x7fffffffffffffff, 0x7fffffffffffffff};  // |lanes 2, 3|
  const double e0 = f.e0, deck_off = f.deck_off;
  constexpr int deck = Deck;  // (a constant lane: f.deck, dispatched on)
  // (input, dashpot) power at the lanes' velocities: (-(sum m v) a_g, sum (c v) v), the
  // pairs (m v, (c v) v) of lanes 0, 1, 2 interleaved from the two products.
  const d4 MR = {L.pw[0][0], L.pw[1][0], L.pw[2][0], 0.0}, DASH = {L.pw[0][1], L.pw[1][1], L.pw[2][1], 0.0};
  auto power = [&](const d4& v, double ag) { return lanes::power<R>(MR, DASH, v, ag); };
  // The two switches' values g + w . q and curvatures |w . q''| as the lanes (g_0, g_1,
  // |c_0|, |c_1|), each sum over the dofs pairwise, (w_0 z_0 + w_1 z_1) + (w_2 z_2 + 0),
  // as kernel_general forms it, then g added.
  auto switches = [&](const d4& x, const d4& a, d4& out_sc) {  // (out: a d4 return changes the ABI)
    const d4 wx0 = W0 * x, wx1 = W1 * x, wa0 = W0 * a, wa1 = W1 * a;
    const d4 px = __builtin_shufflevector(wx0, wx1, 0, 4, 2, 6) + __builtin_shufflevector(wx0, wx1, 1, 5, 3, 7);
    const d4 pa = __builtin_shufflevector(wa0, wa1, 0, 4, 2, 6) + __builtin_shufflevector(wa0, wa1, 1, 5, 3, 7);
    const d4 sc = __builtin_shufflevector(px, pa, 0, 1, 4, 5) + __builtin_shufflevector(px, pa, 2, 3, 6, 7) + G;
    out_sc = reinterpret_cast<d4>(reinterpret_cast<Mask4>(sc) & abs_hi);
  };
  auto reduced = [&](const d4& x, const d4& v, const d4& a, double* z) {
    for (int l = 0; l < R; ++l) z[l] = x[l], z[R + l] = v[l], z[2 * R + l] = a[l];
  };
  double ag0 = ag_(t);
  long grid_left = 0;  // the record on the kernel's step grid: grid_from
  const double* grid = nullptr;
  d4 sc0, sc1;
  switches(X, A, sc0);
  d2 p0 = Exact ? d2{} : power(V, ag0);  // (Simpson's; the exact ledger is at its nodes)
  d2 e = {energy_.input_J, energy_.damping_J};
  const double e_damp = energy_.equivalent_damper_J;
  const double fixed = energy_.initial_J - energy_.impact_dissipated_J - energy_.plastic_J;
  d2 max_in_res = {out.max_abs_input_J, max_residual_};  // (max |input|, max |residual|)
  DeckExtremes ext(out);
  for (; n + m <= n_end; n += m) {
    if (grid_left == 0) grid = grid_from(n + m, m, n_end, grid_left);
    const double ag1 = *grid++;
    --grid_left;
    d4 Z1[3];
    for (int r = 0; r < 3; ++r) {
      Z1[r] = L.C[r] + L.B0[r] * ag0 + L.B1[r] * ag1;
      Z1[r] += L.K[r][0] * X;
      Z1[r] += L.K[r][1] * V;
      if constexpr (!Exact) Z1[r] += L.K[r][2] * A;  // (the exact step does not read q'')
    }
    const d4 &X1 = Z1[0], &V1 = Z1[1], &A1 = Z1[2];
    switches(X1, A1, sc1);
    // Clear at the end, and inside: |g''| <= max(|g''(0)|, |g''(h)|) (linear acceleration).
    const d4 lo = sc0 < sc1 ? sc0 : sc1, hi = sc0 > sc1 ? sc0 : sc1;
    const d2 margin = __builtin_shufflevector(lo, lo, 0, 1) - hh8 * __builtin_shufflevector(hi, hi, 2, 3) - sw_clear;
    const double xd = X1[deck] + deck_off;
    if (!(margin[0] > 0.0) || !(margin[1] > 0.0) || !(std::abs(xd) <= std::numeric_limits<double>::max())) break;

    d2 p1 = {};
    if constexpr (!Exact) {
      p1 = power(V1, ag1);
      const d4 VM = V + h8 * (3.0 * A + A1);
      const d2 pm = power(VM, 0.5 * (ag0 + ag1));
      e += h6 * (p0 + 4.0 * pm + p1);
      // The deck's extremes inside the step, on the cubic: only where its velocity can vanish.
      const double v = V[deck], v1 = V1[deck], a = A[deck], a1 = A1[deck];
      if (!(v * v1 > 0.0 && std::min(std::abs(v), std::abs(v1)) > h8 * std::abs(a1 - a)))
        ext.note_cubic(X[deck] + deck_off, v, a, a1, static_cast<double>(n + m) * hf - h, h);
    } else {
      lanes::gauss_ledger<R>(f, MR, DASH, X, V, ag0, ag1, e);
      if (V[deck] * V1[deck] < 0.0) {
        double z0[N], z1[N];
        reduced(X, V, A, z0);
        reduced(X1, V1, A1, z1);
        clean_upper();
        kernel_interior_peak(mask, R, z0, z1, static_cast<double>(n + m) * hf - h, h, ext, out);
      }
    }
    ext.note(xd, static_cast<double>(n + m) * hf);
    const d4 S = (L.QL + L.QX * X1) * X1 + (L.QV * V1) * V1;
    double stored = e0;
    for (int l = 0; l < R; ++l) stored += S[l];
    const double residual = fixed + e[0] - (stored + e[1] + e_damp);
    max_in_res = max_lanes(max_in_res, abs_lanes(d2{e[0], residual}));
    X = X1, V = V1, A = A1;
    sc0 = sc1, p0 = p1;
    ag0 = ag1;
    if (history && (n + m) % stride == 0) {
      t = static_cast<double>(n + m) * hf;
      double z[N];
      reduced(X, V, A, z);
      clean_upper();
      kernel_write_back(mask, R, z, e[0], e[1], e_damp, max_in_res[1], max_in_res[0], k, out, true);
      record(k, t, out);
    }
  }
  if (n > n_start) t = static_cast<double>(n) * hf;
  out.wide_kernel_steps += n - n_start;
  double z[N];
  reduced(X, V, A, z);
  clean_upper();
  kernel_write_back(mask, R, z, e[0], e[1], e_damp, max_in_res[1], max_in_res[0], k, out, false);
  ext.to(out);
  return n;
}

#if BRIDGEPOUND_AVX_LANES
template <int R, bool Exact, int Deck>
[[gnu::target("avx")]] long Engine::kernel_lanes_avx(const Recurrence& f, int m, std::uint32_t mask, Kinematics& k, double& t,
                                                   long n, long n_end, RunResult& out) {
  return kernel_lanes<R, Exact, Deck>(f, m, mask, k, t, n, n_end, out);
}
/// (AVX-512's 32 registers hold the loop's values without spilling; no FMA contraction in
/// this file, so its lanes still do the scalar operations.)
template <int R, bool Exact, int Deck>
[[gnu::target("avx512f,avx512vl")]] long Engine::kernel_lanes_avx512(const Recurrence& f, int m, std::uint32_t mask,
                                                                   Kinematics& k, double& t, long n, long n_end,
                                                                   RunResult& out) {
  return kernel_lanes<R, Exact, Deck>(f, m, mask, k, t, n, n_end, out);
}
#endif

}  // namespace bridgepound::integrate::detail
