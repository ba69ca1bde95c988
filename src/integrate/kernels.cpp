// The recurrence kernels (docs/theory.md §5b): whole steps of one contact state by its
// recurrence while every switching function stays clear, with the general step's ledger
// and extremes. One translation unit with their dispatch: the general kernel (fixed sizes
// for the common shapes), the one-dof kernel of models 1 and 3 (pairs in SSE2 registers),
// and model 2's AVX / AVX-512 lanes, each the same arithmetic as the general step's.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "detail/exact_extreme.hpp"
#include "detail/lanes.hpp"
#include "detail/ledger.hpp"

namespace bridgepound::integrate::detail {

void Engine::kernel_interior_peak(std::uint32_t mask, int r, const double* z0, const double* z1, double t, double h,
                                  DeckExtremes& ext, RunResult& out) {
  Kinematics k0, k1;
  expand_reduced(systems_[mask], r, z0, k0);
  expand_reduced(systems_[mask], r, z1, k1);
  ext.to(out);
  interior_peak(mask, k0, k1, t, h, out);
  ext = DeckExtremes(out);
}

void Engine::merge_kernel_ranges(std::uint32_t mask, const Range* q, const Range* v, const Range* gaps,
                                 const Recurrence& f) {
  const StateSystem& sys = systems_[mask];
  for (int i = 0; i < n_; ++i) {
    const int j = sys.group[i];
    if (q[j].max < q[j].min) return;  // no step taken
    if (i != m_.deck) x_range_[i].note(q[j].max + sys.s0(i)), x_range_[i].note(q[j].min + sys.s0(i));
    v_range_[i].note(v[j].max), v_range_[i].note(v[j].min);
  }
  for (int i = 0; i < f.ngap; ++i)
    gap_rate_[f.gap_index[i]] = std::max({gap_rate_[f.gap_index[i]], std::abs(gaps[i].max), std::abs(gaps[i].min)});
}

long Engine::kernel_steps(std::uint32_t mask, Kinematics& k, double& t, long n, long n_end, RunResult& out) {
  if (!recurrences_[mask]) {
    recurrences_[mask] = std::make_unique<Recurrence>();
    build_recurrence(mask, *recurrences_[mask], s_.dt_s, true);
  }
  const Recurrence& fine = *recurrences_[mask];
  if (fine.status != Recurrence::Status::kReady) return n;
  const int m = macro_.empty() ? 1 : macro_[mask];
  if (m == 1) return run_kernel(fine, 1, mask, k, t, n, n_end, out);
  // Sub-steps up to the next multiple of m, then m at a time while clear, then the rest.
  const long aligned = std::min(n_end, (n + m - 1) / m * m);
  if (n < aligned) {
    n = run_kernel(fine, 1, mask, k, t, n, aligned, out);
    if (n < aligned) return n;
  }
  if (!macro_recurrences_[mask]) {
    macro_recurrences_[mask] = std::make_unique<Recurrence>();
    build_recurrence(mask, *macro_recurrences_[mask], m * s_.dt_s, false);
  }
  if (macro_recurrences_[mask]->status == Recurrence::Status::kReady) {
    n = run_kernel(*macro_recurrences_[mask], m, mask, k, t, n, n_end, out);
    if (n + m <= n_end) return n;  // stopped at an event or a close call
  }
  return run_kernel(fine, 1, mask, k, t, n, n_end, out);
}

long Engine::run_kernel(const Recurrence& f, int m, std::uint32_t mask, Kinematics& k, double& t, long n, long n_end,
                        RunResult& out) {
  // The common shapes get loops of fixed length (models 1 and 3: one dof, two gaps;
  // model 2: up to three dofs, two or four switches); any other takes the same code with
  // counts read at run time.
  const bool exact = s_.integrator == model::IntegratorKind::kExact;
  if (f.r == 1 && f.nsw == 2 && f.sw[0].dip && f.sw[1].dip) {
    // Models 1 and 3 between events: the one-dof loop with everything in registers.
    const bool combine = f.sw[0].combine != FastSwitch::Combine::kNone || f.sw[1].combine != FastSwitch::Combine::kNone;
#define BRIDGEPOUND_FAST_1DOF(E, T)                                                                       \
  if (combine)                                                                                            \
    return f.has_dampers ? kernel_one_dof<E, true, true, T>(f, m, mask, k, t, n, n_end, out)               \
                         : kernel_one_dof<E, true, false, T>(f, m, mask, k, t, n, n_end, out);             \
  return f.has_dampers ? kernel_one_dof<E, false, true, T>(f, m, mask, k, t, n, n_end, out)                \
                       : kernel_one_dof<E, false, false, T>(f, m, mask, k, t, n, n_end, out)
    if (track_all_) {
      if (exact) {
        BRIDGEPOUND_FAST_1DOF(true, true);
      }
      BRIDGEPOUND_FAST_1DOF(false, true);
    }
    if (exact) {
      BRIDGEPOUND_FAST_1DOF(true, false);
    }
    BRIDGEPOUND_FAST_1DOF(false, false);
#undef BRIDGEPOUND_FAST_1DOF
  }
#if BRIDGEPOUND_AVX_LANES
  // (The lanes keep the deck's extremes only: with track_extremes, kernel_general.)
  const VectorIsa isa = f.lanes.ready && !track_all_ ? lane_isa(s_.vector_isa) : VectorIsa::kSse2;
  if (isa != VectorIsa::kSse2) {
    // Model 2 between impacts: the dofs side by side in AVX lanes, AVX-512's build where
    // the CPU has it.
#define BRIDGEPOUND_LANES(R, D)                                                                   \
  if (isa == VectorIsa::kAvx512)                                                                  \
    return exact ? kernel_lanes_avx512<R, true, D>(f, m, mask, k, t, n, n_end, out)                 \
                 : kernel_lanes_avx512<R, false, D>(f, m, mask, k, t, n, n_end, out);               \
  return exact ? kernel_lanes_avx<R, true, D>(f, m, mask, k, t, n, n_end, out)                      \
               : kernel_lanes_avx<R, false, D>(f, m, mask, k, t, n, n_end, out)
    switch (f.r * 4 + f.deck) {
      case 12 + 0: BRIDGEPOUND_LANES(3, 0);
      case 12 + 1: BRIDGEPOUND_LANES(3, 1);
      case 12 + 2: BRIDGEPOUND_LANES(3, 2);
      case 8 + 0: BRIDGEPOUND_LANES(2, 0);
      default: BRIDGEPOUND_LANES(2, 1);
    }
#undef BRIDGEPOUND_LANES
  }
#endif
#define BRIDGEPOUND_FAST(R, S)                                                   \
  return exact ? kernel_general<R, S, true>(f, m, mask, k, t, n, n_end, out) \
               : kernel_general<R, S, false>(f, m, mask, k, t, n, n_end, out)
  switch (f.r * 8 + f.nsw) {
    case 8 + 0: BRIDGEPOUND_FAST(1, 0);
    case 8 + 2: BRIDGEPOUND_FAST(1, 2);
    case 8 + 4: BRIDGEPOUND_FAST(1, 4);
    case 16 + 2: BRIDGEPOUND_FAST(2, 2);
    case 16 + 4: BRIDGEPOUND_FAST(2, 4);
    case 24 + 2: BRIDGEPOUND_FAST(3, 2);
    case 24 + 4: BRIDGEPOUND_FAST(3, 4);
    default: break;
  }
  switch (f.r) {
    case 1: BRIDGEPOUND_FAST(1, -1);
    case 2: BRIDGEPOUND_FAST(2, -1);
    case 3: BRIDGEPOUND_FAST(3, -1);
    default: return n;
  }
#undef BRIDGEPOUND_FAST
}

/// Nominal steps of one contact state by its recurrence, from step n while every
/// switching function stays clear of its boundary (with a bound on the step's cubic for
/// displacements), so no event can fall inside; returns the first step it did not take,
/// which the general step then takes with event location. The energy ledger and the
/// deck's extremes are those of the general step (Simpson on the step's interpolant, or
/// the exact integrator's Gauss nodes). Fixed sizes, no allocation, no call per step.
template <int R, int S, bool E>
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
  auto general = [&](const Form& form, const double* z, double ag) {
    double g = form.g0 + form.w_ag * ag;
    for (int j = 0; j < N; ++j) g += form.w[j] * z[j];
    return g;
  };
  auto value = [&](const FastSwitch& s, const double* z, double ag) {
    double a;
    if (s.dip) {
      // (w_0 q_0 + w_1 q_1) + w_2 q_2, then g0: kernel_lanes' order.
      a = s.a.w[0] * z[0];
      for (int j = 1; j < R; ++j) a += s.a.w[j] * z[j];
      a += s.a.g0;
    } else {
      a = general(s.a, z, ag);
    }
    if (s.combine == FastSwitch::Combine::kNone) return a;
    const double b = general(s.b, z, ag);
    return s.combine == FastSwitch::Combine::kMin ? std::min(a, b) : std::max(a, b);
  };
  double ag0 = ag_(t);
  long grid_left = 0;  // the record on the kernel's step grid: grid_from
  const double* grid = nullptr;
  // Switching values and their second derivatives w . q'' at the step's start and end.
  // (Fixed-length copies rather than swapped pointers, so they can stay in registers.)
  constexpr int kCopy = S >= 0 ? S : kFastMaxSwitches;
  double g0[kFastMaxSwitches] = {}, g1[kFastMaxSwitches] = {}, c0[kFastMaxSwitches] = {}, c1[kFastMaxSwitches] = {};
  auto curvature = [&](const FastSwitch& s, const double* z) {
    double c = 0.0;
    for (int j = 0; j < R; ++j) c += s.a.w[j] * z[2 * R + j];
    return std::abs(c);
  };
  for (int i = 0; i < nsw; ++i) g0[i] = value(f.sw[i], y, ag0), c0[i] = curvature(f.sw[i], y);
  // Dashpot, damper and input powers at a velocity.
  struct Power {
    double input, dash, damp;
  };
  auto power = [&](const double* v, double ag) {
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
  };
  double e_in = energy_.input_J, e_dash = energy_.damping_J, e_damp = energy_.equivalent_damper_J;
  const double fixed = energy_.initial_J - energy_.impact_dissipated_J - energy_.plastic_J;
  double max_res = max_residual_, max_in = out.max_abs_input_J;
  DeckExtremes ext(out);
  auto note = [&](double x, double at) { ext.note(x, at); };
  // track_extremes: each reduced dof's q and q', each engaged gap's rate, over this run.
  const bool track = track_all_;
  Range q_range[R], v_range[R], gap_range[kFastMaxSwitches];
  Power p0 = power(y + R, ag0);
  auto write_back = [&](bool for_record) {
    kernel_write_back(mask, R, y, e_in, e_dash, e_damp, max_res, max_in, k, out, for_record);
  };
  for (; n + m <= n_end; n += m) {
    const double t1 = static_cast<double>(n + m) * hf;
    if (grid_left == 0) grid = grid_from(n + m, m, n_end, grid_left);
    const double ag1 = *grid++;
    --grid_left;
    double y1[N];
    for (int i = 0; i < N; ++i) y1[i] = f.c[i] + f.b0[i] * ag0 + f.b1[i] * ag1;
    // (The exact step does not depend on q'': its columns of A are zero and skipped.)
    if (R > 1 && f.decoupled) {
      // The same sums without the zero products, in the same order.
      for (int j = 0; j < (exact ? 2 * R : N); ++j)
        for (int i = j % R; i < N; i += R) y1[i] += f.At[j][i] * y[j];
    } else {
      for (int j = 0; j < (exact ? 2 * R : N); ++j)
        for (int i = 0; i < N; ++i) y1[i] += f.At[j][i] * y[j];
    }
    bool clear = true;
    for (int i = 0; i < nsw; ++i) {
      // Clear at the end, and for a displacement also inside: |g''| <= max(|g''(0)|,
      // |g''(h)|) (linear acceleration), so g stays above its chord less |g''| h^2 / 8.
      const FastSwitch& s = f.sw[i];
      g1[i] = value(s, y1, ag1);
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
        const Power pn = power(v, ag0 + (ag1 - ag0) * f.node_frac[nd]);
        e_in += f.node_weight[nd] * pn.input;
        e_dash += f.node_weight[nd] * pn.dash;
        e_damp += f.node_weight[nd] * pn.damp;
      }
      if (y[R + f.deck] * y1[R + f.deck] < 0.0) kernel_interior_peak(mask, R, y, y1, t1 - h, h, ext, out);
    }
    note(xd, t1);
    if (track) kernel_track_step<R>(mask, f, y, y1, t1 - h, h, q_range, v_range, gap_range);
    // Kinetic (diagonal in q') plus strain energy (q's block of Q, diagonal in model 2).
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
  if (track) merge_kernel_ranges(mask, q_range, v_range, gap_range, f);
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
  auto combine = [](const FastSwitch& sw, double av, double x1, double v1, double a1, double ag) {
    const Form& b = sw.b;
    double bv = b.g0 + b.w_ag * ag;
    bv += b.w[0] * x1, bv += b.w[1] * v1, bv += b.w[2] * a1;
    return sw.combine == FastSwitch::Combine::kMin ? std::min(av, bv) : std::max(av, bv);
  };
  auto switches = [&](d2 xv1, double a1, double ag) {
    d2 g = sw_g + sw_w * d2{xv1[0], xv1[0]};
    if constexpr (Combine) {
      if (combine0) g[0] = combine(s0, g[0], xv1[0], xv1[1], a1, ag);
      if (combine1) g[1] = combine(s1, g[1], xv1[0], xv1[1], a1, ag);
    }
    return g;
  };
  // (input, dashpot) power at a velocity: (-(m v) ag, (c v) v).
  const d2 pw = {f.mr[0], f.dash[0]};
  auto power = [&](double v, double ag) { return pw * d2{v, v} * d2{-ag, v}; };
  const double damp = f.D[0][0];
  const double deck_off = f.deck_off;
  // Stored energy e0 + (l + qxx x) x + qvv v v, the two terms as a pair.
  const d2 q_lin = {f.l[0], 0.0}, q_sq = {f.Q[0][0], f.Q[1][1]};
  const double e0 = f.e0;
  // The exact integrator's Gauss nodes (one panel: three) for its ledger.
  const bool three_nodes = Exact && f.nodes == 3;
  d2 n01[6] = {}, frac01 = {}, w01 = {};
  double n2[6] = {}, frac2 = 0.0, w2 = 0.0;
  if (three_nodes) {
    for (int c = 0; c < 6; ++c) n01[c] = d2{f.node_v[0][c][0], f.node_v[1][c][0]}, n2[c] = f.node_v[2][c][0];
    frac01 = d2{f.node_frac[0], f.node_frac[1]}, frac2 = f.node_frac[2];
    w01 = d2{f.node_weight[0], f.node_weight[1]}, w2 = f.node_weight[2];
  }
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
      // The velocities at nodes 0 and 1 as a pair, node 2 alone; the sums in node order.
      d2 vn = n01[3] * ag0 + n01[4] * ag1 + n01[5];
      vn += n01[0] * x, vn += n01[1] * v;
      double vn2 = n2[3] * ag0 + n2[4] * ag1 + n2[5];
      vn2 += n2[0] * x, vn2 += n2[1] * v;
      const double dag = ag1 - ag0;
      const d2 agn = ag0 + dag * frac01;
      const d2 in = (f.mr[0] * vn) * -agn, dash = (f.dash[0] * vn) * vn;
      const d2 win = w01 * in, wdash = w01 * dash;
      e += d2{win[0], wdash[0]};
      e += d2{win[1], wdash[1]};
      e += w2 * power(vn2, ag0 + dag * frac2);
      if constexpr (Damp) {
        e_damp += w01[0] * (damp * vn[0] * vn[0]);
        e_damp += w01[1] * (damp * vn[1] * vn[1]);
        e_damp += w2 * (damp * vn2 * vn2);
      }
    } else {
      for (int nd = 0; nd < f.nodes; ++nd) {
        const auto& mv = f.node_v[nd];
        double vn = mv[3][0] * ag0 + mv[4][0] * ag1 + mv[5][0];
        vn += mv[0][0] * x, vn += mv[1][0] * v;
        const d2 pn = power(vn, ag0 + (ag1 - ag0) * f.node_frac[nd]);
        const double wn = f.node_weight[nd];
        e += wn * pn;
        if constexpr (Damp) e_damp += wn * (damp * vn * vn);
      }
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
  auto power = [&](const d4& v, double ag) {
    const d4 mv = MR * v, cvv = (DASH * v) * v;
    const d4 lo = __builtin_shufflevector(mv, cvv, 0, 4, 2, 6), hi = __builtin_shufflevector(mv, cvv, 1, 5, 3, 7);
    d2 p = d2{0.0, 0.0} + __builtin_shufflevector(lo, lo, 0, 1);
    p += __builtin_shufflevector(hi, hi, 0, 1);
    if constexpr (R == 3) p += __builtin_shufflevector(lo, lo, 2, 3);
    return p * d2{-ag, 1.0};
  };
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
      const double dag = ag1 - ag0;
      if (f.nodes == 3) {
        // One panel: the three nodes side by side in the lanes, dof by dof; the sums over
        // the dofs and then over the nodes in kernel_general's order.
        const d4 agn = ag0 + dag * L.node_frac;
        d4 mv = {}, cvv = {};
        for (int j = 0; j < R; ++j) {
          const d4(&M)[5] = L.ND[j];
          d4 vn = M[0] * ag0 + M[1] * ag1 + M[2];
          vn += M[3] * X[j];
          vn += M[4] * V[j];
          mv += L.pw[j][0] * vn;
          cvv += (L.pw[j][1] * vn) * vn;
        }
        const d4 w_in = L.node_weight * (-mv * agn), w_dash = L.node_weight * cvv;
        e += __builtin_shufflevector(w_in, w_dash, 0, 4);
        e += __builtin_shufflevector(w_in, w_dash, 1, 5);
        e += __builtin_shufflevector(w_in, w_dash, 2, 6);
      } else {
        for (int nd = 0; nd < f.nodes; ++nd) {
          const d4(&M)[5] = L.NM[nd];
          d4 VN = M[0] * ag0 + M[1] * ag1 + M[2];
          VN += M[3] * X;
          VN += M[4] * V;
          e += f.node_weight[nd] * power(VN, ag0 + dag * f.node_frac[nd]);
        }
      }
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
