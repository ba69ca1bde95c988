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
#include "detail/kernel_general.hpp"
#include "detail/kernel_lanes.hpp"
#include "detail/kernel_one_dof.hpp"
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

void Engine::kernel_ranges_start(std::uint32_t mask, const Recurrence& f, int r, Range* v, Range* gaps,
                                 bool rate_from_v) const {
  const StateSystem& sys = systems_[mask];
  double lo[kMaxDof], hi[kMaxDof];
  for (int j = 0; j < r; ++j) lo[j] = -std::numeric_limits<double>::infinity(), hi[j] = -lo[j];
  for (int i = 0; i < n_; ++i) {
    const int j = sys.group[i];
    lo[j] = std::max(lo[j], v_range_[i].min), hi[j] = std::min(hi[j], v_range_[i].max);
  }
  if (rate_from_v) {
    // |w| (rate / |w| (1 - 1e-15)) <= rate whatever the roundings (three, each 2^-53).
    for (int g = 0; g < f.ngap; ++g) {
      const double w = std::abs(f.gap_w[g][0]);
      if (!(w > 0.0)) continue;
      const double bound = gap_rate_[static_cast<std::size_t>(f.gap_index[g])] / w * (1.0 - 1e-15);
      lo[0] = std::max(lo[0], -bound), hi[0] = std::min(hi[0], bound);
    }
  } else {
    for (int g = 0; g < f.ngap; ++g) {
      const double rate = gap_rate_[static_cast<std::size_t>(f.gap_index[g])];
      gaps[g].note(rate), gaps[g].note(-rate);
    }
  }
  for (int j = 0; j < r; ++j)
    if (lo[j] <= hi[j]) v[j].note(lo[j]), v[j].note(hi[j]);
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
  Recurrence& fine = *recurrences_[mask];
  if (fine.status != Recurrence::Status::kReady) return n;
  if (fine.loads_move && fine.offsets_version != offsets_version_) refresh_recurrence_loads(mask, fine);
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
  Recurrence& macro = *macro_recurrences_[mask];
  if (macro.status == Recurrence::Status::kReady) {
    if (macro.loads_move && macro.offsets_version != offsets_version_) refresh_recurrence_loads(mask, macro);
    n = run_kernel(macro, m, mask, k, t, n, n_end, out);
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
#define BRIDGEPOUND_FAST(R, S)                                                          \
  return exact ? kernel_general<R, S, true, false>(f, m, mask, k, t, n, n_end, out) \
               : kernel_general<R, S, false, false>(f, m, mask, k, t, n, n_end, out)
  if (f.has_rates || f.has_forces) {
    // A yielding spring's states: its rate's switching function and its constant force.
#define BRIDGEPOUND_RATE(R)                                                             \
  return exact ? kernel_general<R, -1, true, true>(f, m, mask, k, t, n, n_end, out) \
               : kernel_general<R, -1, false, true>(f, m, mask, k, t, n, n_end, out)
    switch (f.r) {
      case 1: BRIDGEPOUND_RATE(1);
      case 2: BRIDGEPOUND_RATE(2);
      case 3: BRIDGEPOUND_RATE(3);
      default: return n;
    }
#undef BRIDGEPOUND_RATE
  }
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

}  // namespace bridgepound::integrate::detail
