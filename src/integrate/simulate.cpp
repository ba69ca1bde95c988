#include "bridgepound/integrate/simulate.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <array>
#include <fmt/format.h>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/interrupt.hpp"
#include "bridgepound/core/limits.hpp"

namespace bridgepound::integrate {

using model::kGround;
using model::kMaxDof;

const char* event_kind_name(EventKind kind) {
  switch (kind) {
    case EventKind::kClose: return "close";
    case EventKind::kOpen: return "open";
    case EventKind::kImpact: return "impact";
    case EventKind::kContactBegin: return "contact_begin";
    case EventKind::kContactEnd: return "contact_end";
  }
  return "?";
}

double Energy::residual_J() const {
  return initial_J + input_J - (kinetic_J + strain_J + damping_J + impact_dissipated_J + equivalent_damper_J);
}

namespace {

using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
using Ldlt = Eigen::LDLT<Mat>;

/// Real roots of A s^2 + B s + C = 0 on a step of length h (a linear equation where the
/// quadratic term is negligible over the step), by the cancellation-free formula.
int quadratic_roots(double A, double B, double C, double h, double roots[2]) {
  int n = 0;
  if (std::abs(A) * h < 1e-12 * (std::abs(B) + std::abs(C) / h)) {
    if (B != 0.0) roots[n++] = -C / B;
    return n;
  }
  const double disc = B * B - 4.0 * A * C;
  if (disc < 0.0) return 0;
  const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
  if (q != 0.0) roots[n++] = C / q;
  roots[n++] = q / A;
  return n;
}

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

/// Solves the symmetric positive definite system A x = b of a small state (r <= 3) by
/// Cholesky on the stack: the probe steps of event location have a new step length, so a
/// new effective stiffness, each time. Returns false where A is not positive definite.
bool solve_small_spd(const Mat& A, const Vec& b, Vec& x) {
  const int r = static_cast<int>(A.rows());
  double L[3][3] = {};
  for (int j = 0; j < r; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    if (!(d > 0.0)) return false;
    L[j][j] = std::sqrt(d);
    for (int i = j + 1; i < r; ++i) {
      double v = A(i, j);
      for (int k = 0; k < j; ++k) v -= L[i][k] * L[j][k];
      L[i][j] = v / L[j][j];
    }
  }
  double z[3];
  for (int i = 0; i < r; ++i) {
    double v = b(i);
    for (int k = 0; k < i; ++k) v -= L[i][k] * z[k];
    z[i] = v / L[i][i];
  }
  x.resize(r);
  for (int i = r - 1; i >= 0; --i) {
    double v = z[i];
    for (int k = i + 1; k < r; ++k) v -= L[k][i] * x(k);
    x(i) = v / L[i][i];
  }
  return true;
}

/// An element whose state can switch; bit i of the contact-state mask is its state.
enum class SwitchKind : std::uint8_t {
  kGap,    ///< bit set: engaged
  kSoil,   ///< bit set: on the negative (x < 0) branch
  kStick,  ///< bit set: the impact pair moves as one body
};
struct Switch {
  SwitchKind kind;
  int index;  ///< into model.gaps, model.ground_springs or model.impacts
};

/// The linear system of one contact state, in reduced coordinates q (x = T q + s0):
///   Mr q'' + Cr q' + Kr q = fr - mr1 a_g(t)
/// Mr is diagonal because every column of T selects a group of dofs moving together.
struct StateSystem {
  int n = 0;             ///< full dofs
  int r = 0;             ///< reduced dofs
  int group[kMaxDof];    ///< reduced index of each full dof
  Vec s0;                ///< offsets, x = T q + s0
  Vec mr;                ///< diagonal of Mr (= Tᵀ M 1, also the load vector)
  Mat Kr, Cr;
  Vec fr;
  Mat K, C;              ///< full matrices of this state, for contact forces
  Vec f;
  int master[kMaxDof];   ///< a full dof standing for each reduced one
  bool has_full_step = false;
  Ldlt full_step;        ///< factorization of the effective stiffness for the nominal dt
  /// Kr and Cr diagonal (no spring or dashpot between reduced dofs: model 2, and every
  /// one-dof state): the steps solve dof by dof, without a factorization.
  bool diagonal = false;
  Eigen::MatrixXd exact_step;  ///< exact integrator: exp of the augmented matrix for dt
  std::vector<Eigen::MatrixXd> exact_nodes;  ///< the same for the Gauss nodes of the energy sums
};

struct Kin {
  Vec x, v, a;  ///< full coordinates
};

struct WilsonCoef {
  double a0, a1, a2, a3, a4, a5, a6, a7, a8, theta, h;
  WilsonCoef(double theta_in, double h_in) : theta(theta_in), h(h_in) {
    const double th = theta * h;
    a0 = 6.0 / (th * th);
    a1 = 3.0 / th;
    a2 = 2.0 * a1;
    a3 = th / 2.0;
    a4 = a0 / theta;
    a5 = -a2 / theta;
    a6 = 1.0 - 3.0 / theta;
    a7 = h / 2.0;
    a8 = h * h / 6.0;
  }
};

/// Reduced dofs the fixed-size recurrence kernel handles; a larger contact state (a
/// multi-span bridge) takes the general step, which gives the same result more slowly.
inline constexpr int kFastMaxR = 3;
inline constexpr int kFastMaxN = 3 * kFastMaxR;
inline constexpr int kFastMaxSwitches = 8;
inline constexpr int kFastMaxNodes = 12;    ///< Gauss nodes of an exact step's energy sums

#if defined(__x86_64__) || defined(__i386__)
#define BRIDGEPOUND_AVX_LANES 1
/// The newest of the lane kernel's builds the CPU (and its operating system) runs, up to
/// `ceiling`.
VectorIsa lane_isa(VectorIsa ceiling) {
  static const VectorIsa best = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl")
                                    ? VectorIsa::kAvx512
                                    : __builtin_cpu_supports("avx") ? VectorIsa::kAvx : VectorIsa::kSse2;
  return std::min(best, ceiling);
}
/// In a kernel built for AVX, before it calls code built without: the upper halves of
/// ymm0-15 cleared, as the ABI expects, so the SSE code does not run with a false
/// dependency on each register's upper half (GCC 12 leaves out its own vzeroupper before
/// some calls to this file's functions; such a call's SSE code ran four times slower).
/// The registers are declared clobbered: nothing is kept in them across it (nor across
/// the call that follows).
[[gnu::always_inline]] inline void clean_upper() {
  asm volatile("vzeroupper" ::: "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9",
               "xmm10", "xmm11", "xmm12", "xmm13", "xmm14", "xmm15");
}
#else
#define BRIDGEPOUND_AVX_LANES 0
inline void clean_upper() {}
#endif

/// An affine function w . y + w_ag a_g + g0 of the reduced state y = (q, q', q'') of one
/// contact state and the ground acceleration at the same instant.
struct Form {
  double w[kFastMaxN] = {};
  double w_ag = 0.0;
  double g0 = 0.0;
};

/// A switching function in the kernel: sign * a (or sign * min(a, b) for a compression-only
/// damper, whose spring stretch and force must both stay compressive).
struct FastSwitch {
  enum class Combine : std::uint8_t { kNone, kMin, kMax };
  Form a, b;               ///< with the sign folded in: the value is a, min(a, b) or max(a, b)
  Combine combine = Combine::kNone;
  bool dip = false;        ///< a is a displacement (weights on q only): the step's cubic may dip
  double clear = 0.0;      ///< the step is the kernel's only while the value stays above this
};

using Lane4 = double __attribute__((vector_size(32)));  ///< four lanes (GCC/Clang vector extension)

/// A decoupled state's recurrence by lanes, for fast_run_lanes: lane j is reduced dof j;
/// unused lanes are zero. Row block r (0 q, 1 q', 2 q'') of a step
/// is C[r] + B0[r] a_g0 + B1[r] a_g1 + sum_c K[r][c] Z_c (Z_0 = q, Z_1 = q', Z_2 = q'').
struct LaneForm {
  bool ready = false;
  Lane4 C[3] = {}, B0[3] = {}, B1[3] = {}, K[3][3] = {};
  Lane4 QL = {}, QX = {}, QV = {};  ///< stored energy: sum_l (QL + QX q) q + (QV q') q'
  /// Exact integrator: q' at Gauss node nd = NM[nd][0] a_g0 + [1] a_g1 + [2] + [3] q + [4] q'.
  Lane4 NM[kFastMaxNodes][5] = {};
  /// ... and for one panel (three nodes) by nodes: lane nd of ND[j][c] is NM[nd][c][j], with
  /// the nodes' fractions of the step and weights.
  Lane4 ND[kFastMaxR][5] = {}, node_frac = {}, node_weight = {};
  double sw_w[kFastMaxR][2] = {};  ///< the two switches' weights on each lane's q
  double pw[kFastMaxR][2] = {};    ///< each lane's (mass, ground dashpot)
};

/// One contact state's step as a linear recurrence (docs/theory.md, "The recurrence
/// kernel"): every integrator here is affine in the start state and the two loads, so
///   y1 = A y0 + b0 a_g(t) + b1 a_g(t + h) + c
/// for the nominal step h, with A, b0, b1, c found once by applying the general step to unit
/// vectors. Everything else a step needs (switching functions, energy powers, the deck's
/// displacement) is a linear or quadratic form of y, precomputed here too.
struct Recurrence {
  /// (User-provided, so that a new one is not zeroed whole first: node_v, most of its
  /// size, is set only by the exact integrator's build, the only reader.)
  Recurrence() {}
  enum class Status : std::uint8_t { kReady, kUnusable };
  Status status = Status::kUnusable;
  int r = 0;
  double At[kFastMaxN][kFastMaxN] = {};  ///< A transposed: At[j] is column j (packed loads)
  double b0[kFastMaxN] = {}, b1[kFastMaxN] = {}, c[kFastMaxN] = {};
  /// No entry of A couples two reduced dofs (model 2: masses joined only by contacts), so
  /// each dof's (q, q', q'') advances by its own 3 x 3 block.
  bool decoupled = false;
  int deck = 0;              ///< reduced index of the deck
  double deck_off = 0.0;     ///< x_deck = q[deck] + deck_off
  double mr[kFastMaxR] = {};
  double dash[kFastMaxR] = {};  ///< ground dashpots, reduced (always diagonal)
  /// Engaged gap dampers' power sum c (w . q')^2 = q'^T D q', D = sum c w w^T.
  bool has_dampers = false;
  double D[kFastMaxR][kFastMaxR] = {};
  /// Kinetic + strain energy as (q, q')^T Q (q, q') + l . q + e0: every spring's
  /// k/2 (w . q + off)^2 and every mass's m/2 q'^2, expanded once.
  double Q[2 * kFastMaxR][2 * kFastMaxR] = {};
  bool strain_diagonal = false;  ///< Q's q block diagonal (no spring between reduced dofs)
  double l[kFastMaxR] = {};
  double e0 = 0.0;
  int nsw = 0;
  FastSwitch sw[kFastMaxSwitches];
  /// The engaged gaps (their model.gaps index) and the weights of their rate u' on q'.
  int ngap = 0;
  int gap_index[kFastMaxSwitches] = {};
  double gap_w[kFastMaxSwitches][kFastMaxR] = {};
  /// Exact integrator: q' at each Gauss node as a map of (y0, a_g0, a_g1, 1).
  int nodes = 0;
  double node_frac[kFastMaxNodes] = {}, node_weight[kFastMaxNodes] = {};
  double node_v[kFastMaxNodes][kFastMaxN + 3][kFastMaxR];  ///< [node][column][velocity], where nodes > 0
  LaneForm lanes;  ///< the same by lanes, where fast_run_lanes takes the state
};

/// Within a step the method's displacement is the cubic
///   x(s) = x0 + v0 s + a0 s^2/2 + (a1 - a0) s^3 / (6h),
/// which meets the step's end values exactly; its extremes where v(s) = 0 are the peaks.
template <class Note>
void cubic_extremes(double x0, double v0, double a0, double a1, double t, double h, Note&& note) {
  double roots[2];
  const int nr = quadratic_roots((a1 - a0) / (2.0 * h), a0, v0, h, roots);
  for (int i = 0; i < nr; ++i) {
    const double s = roots[i];
    if (!(s > 0.0 && s < h)) continue;
    note(x0 + s * (v0 + s * (0.5 * a0 + s * (a1 - a0) / (6.0 * h))), t + s);
  }
}

/// The deck's extremes as the kernels keep them, in locals: a store through the RunResult
/// each step would make the compiler reload the recurrence after it (they might alias).
struct DeckExtremes {
  double max, min, peak, t_peak;
  explicit DeckExtremes(const RunResult& r)
      : max(r.deck_max_x_m), min(r.deck_min_x_m), peak(r.deck_peak_abs_x_m), t_peak(r.deck_peak_time_s) {}
  void note(double x, double t) {
    max = std::max(max, x);
    min = std::min(min, x);
    if (std::abs(x) > peak) peak = std::abs(x), t_peak = t;
  }
  /// The step's cubic (cubic_extremes) at its interior extremes. Where its reach,
  /// |x(s) - x0| <= h |v0| + h^2 (|a0|/2 + |a1 - a0|/6), with a margin far above the
  /// rounding of its evaluation, keeps it strictly between min and max, no point of it can
  /// change the extremes (|x| < max(|min|, |max|) <= peak too), and none is computed.
  void note_cubic(double x0, double v0, double a0, double a1, double t, double h) {
    const double reach = h * (std::abs(v0) + h * (0.5 * std::abs(a0) + std::abs(a1 - a0) / 6.0));
    const double bound = reach + 1e-12 * (std::abs(x0) + reach);
    if (x0 + bound < max && x0 - bound > min) return;
    cubic_extremes(x0, v0, a0, a1, t, h, [this](double x, double at) { note(x, at); });
  }
  void to(RunResult& r) const {
    r.deck_max_x_m = max, r.deck_min_x_m = min, r.deck_peak_abs_x_m = peak, r.deck_peak_time_s = t_peak;
  }
};

/// The running max and min of one quantity (a dof's displacement or velocity, a gap's rate).
struct Range {
  double max = -std::numeric_limits<double>::infinity(), min = std::numeric_limits<double>::infinity();
  void note(double q) {
    max = std::max(max, q);
    min = std::min(min, q);
  }
  /// q(s) = q0 + d1 s + d2 s^2 + d3 s^3 on a step of length h at its stationary points inside
  /// (0, h), where the cubic's reach, h |d1| + h^2 |d2| + h^3 |d3| (with a margin far above
  /// its evaluation's rounding), can take it out of [min, max]; elsewhere none can.
  void note_cubic(double q0, double d1, double d2, double d3, double h) {
    const double reach = h * (std::abs(d1) + h * (std::abs(d2) + h * std::abs(d3)));
    const double bound = reach + 1e-12 * (std::abs(q0) + reach);
    if (q0 + bound < max && q0 - bound > min) return;
    double roots[2];
    const int nr = quadratic_roots(3.0 * d3, 2.0 * d2, d1, h, roots);
    for (int i = 0; i < nr; ++i)
      if (roots[i] > 0.0 && roots[i] < h) note(q0 + roots[i] * (d1 + roots[i] * (d2 + roots[i] * d3)));
  }
  /// A velocity's step by its cubic Hermite interpolant through (v0, a0) and (v1, a1).
  void note_hermite(double v0, double a0, double v1, double a1, double h) {
    const double dv = (v1 - v0) / h;
    const double d2 = (3.0 * dv - 2.0 * a0 - a1) / h, d3 = (a0 + a1 - 2.0 * dv) / (h * h);
    if (std::isfinite(d3) && std::isfinite(d2)) note_cubic(v0, a0, d2, d3, h);  // (a sub-step too short to matter)
  }
};

using Pair = double __attribute__((vector_size(16)));  ///< two lanes (GCC/Clang vector extension)

/// |x| lane by lane (the sign bits cleared).
inline Pair abs_lanes(Pair x) {
  using Bits = long long __attribute__((vector_size(16)));
  constexpr long long kNoSign = std::numeric_limits<long long>::max();
  return (Pair)((Bits)x & Bits{kNoSign, kNoSign});
}
/// std::max(m, x) lane by lane: a NaN in x leaves m as it is.
inline Pair max_lanes(Pair m, Pair x) { return m < x ? x : m; }

class Engine {
 public:
  Engine(const model::Model& m, const motion::GroundMotion& motion, const SolverSettings& s)
      : m_(m), ag_(motion), s_(s), n_(m.dof()), duration_(motion.analysis_end_s()) {
    if (n_ < 1 || n_ > kMaxDof) throw NumericalError("model has an unsupported number of dofs", 0.0);
    for (int i = 0; i < static_cast<int>(m.gaps.size()); ++i) switches_.push_back({SwitchKind::kGap, i});
    for (int i = 0; i < static_cast<int>(m.ground_springs.size()); ++i)
      if (m.ground_springs[i].is_bilinear()) switches_.push_back({SwitchKind::kSoil, i});
    for (int i = 0; i < static_cast<int>(m.impacts.size()); ++i) switches_.push_back({SwitchKind::kStick, i});
    if (switches_.size() > 12) throw NumericalError("too many switching elements", 0.0);
    bit_of_[static_cast<int>(SwitchKind::kGap)].assign(m.gaps.size(), -1);
    bit_of_[static_cast<int>(SwitchKind::kSoil)].assign(m.ground_springs.size(), -1);
    bit_of_[static_cast<int>(SwitchKind::kStick)].assign(m.impacts.size(), -1);
    for (int i = 0; i < static_cast<int>(switches_.size()); ++i)
      bit_of_[static_cast<int>(switches_[i].kind)][switches_[i].index] = i;
    systems_.resize(std::size_t{1} << switches_.size());
    for (std::uint32_t mask = 0; mask < systems_.size(); ++mask) build_system(mask, systems_[mask]);
    fast_.resize(systems_.size());
    coarse_.resize(systems_.size());
    mass_.resize(n_);
    for (int i = 0; i < n_; ++i) mass_[i] = m.masses[i].mass_kg;
    double w = 0.0;
    for (int i = 0; i < n_; ++i) w += mass_[i] * 9.80665;
    force_tol_ = 1e-10 * w;
    track_ = s.track_extremes;
    if (track_) x_range_.resize(n_), v_range_.resize(n_), gap_rate_.assign(m.gaps.size(), 0.0);
    for (const auto& sys : systems_) {
      // Gershgorin's bound on the largest eigenvalue of Mr^-1 Kr: cheap, and an upper bound.
      for (int i = 0; i < sys.r; ++i) {
        double row = 0.0;
        for (int j = 0; j < sys.r; ++j) row += std::abs(sys.Kr(i, j));
        omega_max_ = std::max(omega_max_, std::sqrt(row / sys.mr(i)));
        double damp = 0.0;
        for (int j = 0; j < sys.r; ++j) damp += std::abs(sys.Cr(i, j));
        rate_max_ = std::max(rate_max_, damp / sys.mr(i));
      }
    }
  }

  const StateSystem& system(std::uint32_t mask) const { return systems_[mask]; }
  std::size_t system_count() const { return systems_.size(); }

  RunResult run();
  /// The shortest period and the shortest damping time over every contact state.
  std::pair<double, double> time_scales() const;
  /// The shortest period and damping time of one contact state.
  static std::pair<double, double> state_scales(const StateSystem& sys);
  /// With the step split into n sub-steps for the stiffest state: each state's kernel
  /// takes the most sub-steps at once (a divisor of n) its own time scales allow.
  void set_macro(int n);
  /// Sets the step (before run): every n-th step of dt is an output step.
  void set_step(double dt_s, int output_stride) {
    s_.dt_s = dt_s;
    s_.output_stride = output_stride;
    grid_[0].stride = grid_[1].stride = 0;  // the blocks are for the former step
  }
  void accumulate(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h);
  /// A switching function linear in the displacements on the step's cubic interpolant from
  /// k0 to k1: g(s) = g[0] + g[1] s + g[2] s^2 + g[3] s^3; false for any other. stretch: a
  /// compression-only damper's gap gives its stretch's cubic (the function itself is the
  /// lesser of that and the damper's force; equal to it without damping), for a first guess.
  bool switch_cubic(std::uint32_t mask, int i, const Kin& k0, const Kin& k1, double h, double g[4],
                    bool stretch = false) const;
  bool interior_dip(std::uint32_t mask, int i, const Kin& k0, const Kin& k1, double h, double& at) const;
  void interior_peak(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h, RunResult& out);
  /// The exact trajectory's extreme of a dof's displacement inside a step in which its
  /// velocity changes sign, noted as note(x, t).
  template <class Note>
  void exact_interior_extreme(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h, int dof,
                              Note&& note);
  /// SolverSettings::track_extremes: every dof's displacement and velocity and every
  /// engaged gap's rate at a state (note_state), and inside a step from k0 to k1 in `mask`
  /// (note_interior; the deck's displacement is interior_peak's).
  void note_state(std::uint32_t mask, const Kin& k);
  void note_interior(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h);
  void cubic_peak(double x0, double v0, double a0, double a1, double t, double h, RunResult& out) const;
  void note_peak(double x, double t, RunResult& out) const {
    DeckExtremes e(out);
    e.note(x, t);
    e.to(out);
  }

 private:
  // ---- assembly -------------------------------------------------------------------
  bool bit(std::uint32_t mask, int i) const { return (mask >> i) & 1u; }

  /// The bit of element `index` of a kind (-1: it has none, a linear soil spring).
  int switch_bit(SwitchKind kind, int index) const { return bit_of_[static_cast<int>(kind)][index]; }

  void build_system(std::uint32_t mask, StateSystem& sys) const {
    sys.n = n_;
    sys.K = Mat::Zero(n_, n_);
    sys.C = Mat::Zero(n_, n_);
    sys.f = Vec::Zero(n_);
    for (int i = 0; i < static_cast<int>(m_.ground_springs.size()); ++i) {
      const auto& g = m_.ground_springs[i];
      const int b = switch_bit(SwitchKind::kSoil, i);
      const bool neg = b >= 0 && bit(mask, b);
      sys.K(g.dof, g.dof) += neg ? g.stiffness_neg_N_per_m : g.stiffness_pos_N_per_m;
    }
    for (const auto& d : m_.ground_dashpots) sys.C(d.dof, d.dof) += d.damping_N_s_per_m;
    for (int i = 0; i < static_cast<int>(m_.gaps.size()); ++i) {
      if (!bit(mask, switch_bit(SwitchKind::kGap, i))) continue;
      const auto& g = m_.gaps[i];
      add_pair(sys.K, g.a, g.b, g.stiffness_N_per_m);
      add_pair(sys.C, g.a, g.b, g.damping_N_s_per_m);
      // k (x_a - x_b - gap): the constant part -k gap moves to the right-hand side.
      if (g.a != kGround) sys.f(g.a) += g.stiffness_N_per_m * g.gap_m;
      if (g.b != kGround) sys.f(g.b) -= g.stiffness_N_per_m * g.gap_m;
    }
    // Constraints of stuck pairs, x_a = x_b + gap, by union of dofs with offsets.
    int parent[kMaxDof];
    double off[kMaxDof];  // x_i = x_parent + off_i
    for (int i = 0; i < n_; ++i) parent[i] = i, off[i] = 0.0;
    auto find = [&](int i, double& o) {
      o = 0.0;
      while (parent[i] != i) o += off[i], i = parent[i];
      return i;
    };
    for (int i = 0; i < static_cast<int>(m_.impacts.size()); ++i) {
      if (!bit(mask, switch_bit(SwitchKind::kStick, i))) continue;
      const auto& p = m_.impacts[i];
      double oa, ob;
      const int ra = find(p.a, oa), rb = find(p.b, ob);
      if (ra == rb) continue;
      parent[ra] = rb;
      off[ra] = ob + p.gap_m - oa;
    }
    sys.r = 0;
    int root_index[kMaxDof];
    for (int i = 0; i < n_; ++i) root_index[i] = -1;
    sys.s0 = Vec::Zero(n_);
    for (int i = 0; i < n_; ++i) {
      double o;
      const int root = find(i, o);
      if (root_index[root] < 0) {
        root_index[root] = sys.r;
        sys.master[sys.r] = root;
        ++sys.r;
      }
      sys.group[i] = root_index[root];
      sys.s0(i) = o;
    }
    Mat T = Mat::Zero(n_, sys.r);
    for (int i = 0; i < n_; ++i) T(i, sys.group[i]) = 1.0;
    sys.mr = Vec::Zero(sys.r);
    for (int i = 0; i < n_; ++i) sys.mr(sys.group[i]) += m_.masses[i].mass_kg;
    sys.Kr = T.transpose() * sys.K * T;
    sys.Cr = T.transpose() * sys.C * T;
    sys.fr = T.transpose() * (sys.f - sys.K * sys.s0);
    sys.diagonal = true;
    for (int i = 0; i < sys.r; ++i)
      for (int j = 0; j < sys.r; ++j)
        if (i != j && (sys.Kr(i, j) != 0.0 || sys.Cr(i, j) != 0.0)) sys.diagonal = false;
  }

  static void add_pair(Mat& A, int a, int b, double k) {
    if (a != kGround) A(a, a) += k;
    if (b != kGround) A(b, b) += k;
    if (a != kGround && b != kGround) A(a, b) -= k, A(b, a) -= k;
  }

  // ---- kinematics in one state ----------------------------------------------------
  Vec reduce(const StateSystem& sys, const Vec& x) const {
    Vec q(sys.r);
    for (int j = 0; j < sys.r; ++j) q(j) = x(sys.master[j]);
    return q;
  }
  void expand(const StateSystem& sys, const Vec& q, const Vec& qd, const Vec& qdd, Kin& k) const {
    k.x.resize(n_), k.v.resize(n_), k.a.resize(n_);
    for (int i = 0; i < n_; ++i) {
      k.x(i) = q(sys.group[i]) + sys.s0(i);
      k.v(i) = qd(sys.group[i]);
      k.a(i) = qdd(sys.group[i]);
    }
  }
  /// Accelerations from equilibrium at (x, v, t) in state `mask`.
  void equilibrium(std::uint32_t mask, Kin& k, double t) const { equilibrium_with(mask, k, ag_(t)); }
  void equilibrium_with(std::uint32_t mask, Kin& k, double ag) const {
    const StateSystem& sys = systems_[mask];
    const Vec q = reduce(sys, k.x), qd = reduce(sys, k.v);
    // (Coefficient-wise products: a general matrix-vector kernel costs more than a 3 x 3.)
    const Vec rhs = sys.fr - sys.mr * ag - sys.Cr.lazyProduct(qd) - sys.Kr.lazyProduct(q);
    Vec qdd(sys.r);
    for (int j = 0; j < sys.r; ++j) qdd(j) = rhs(j) / sys.mr(j);
    expand(sys, q, qd, qdd, k);
  }

  /// One step of length h from `k0` at t in state `mask`, by the chosen integrator.
  void step(std::uint32_t mask, const Kin& k0, double t, double h, Kin& k1, bool nominal) {
    const StateSystem& sys = systems_[mask];
    if (sys.diagonal && s_.integrator == model::IntegratorKind::kWilsonTheta) {
      // wilson_step's diagonal branch straight from and to full coordinates (most of
      // event location's probe steps: a free model 2, and every one-dof state).
      const WilsonCoef c(s_.theta, h);
      const double ag0 = ag_(t), ag_theta = ag0 + s_.theta * (ag_(t + h) - ag0);
      const int r = sys.r;
      double z[3 * kMaxDof];  // (q, q', q''), r values each
      for (int j = 0; j < r; ++j) {
        const int i = sys.master[j];
        wilson_dof(sys, j, c, ag_theta, sys.fr(j), k0.x(i), k0.v(i), k0.a(i), z[j], z[r + j], z[2 * r + j]);
      }
      expand_reduced(sys, r, z, k1);
      return;
    }
    Vec q1, qd1, qdd1;
    reduced_step(mask, sys.fr, reduce(sys, k0.x), reduce(sys, k0.v), reduce(sys, k0.a), ag_(t), ag_(t + h), h,
                 nominal, q1, qd1, qdd1);
    expand(sys, q1, qd1, qdd1, k1);
  }

  /// The same in reduced coordinates, under the loads fr - mr a_g(s) with a_g linear from
  /// ag0 to ag1 over the step (a plain switch: the choice is made once per run and
  /// predicted perfectly). Affine in (q, q', q'', ag0, ag1, fr): the recurrence kernel is
  /// built by applying it to unit vectors.
  void reduced_step(std::uint32_t mask, const Vec& fr, const Vec& q, const Vec& qd, const Vec& qdd, double ag0,
                    double ag1, double h, bool nominal, Vec& q1, Vec& qd1, Vec& qdd1) {
    switch (s_.integrator) {
      case model::IntegratorKind::kWilsonTheta:
        return wilson_step(mask, fr, q, qd, qdd, ag0, ag1, h, nominal, q1, qd1, qdd1);
      case model::IntegratorKind::kNewmark:
        return hht_step(mask, fr, q, qd, qdd, ag0, ag1, h, nominal, 0.0, s_.gamma, s_.beta, q1, qd1, qdd1);
      case model::IntegratorKind::kHht: {
        const double a = s_.alpha;
        return hht_step(mask, fr, q, qd, qdd, ag0, ag1, h, nominal, a, 0.5 * (1.0 - 2.0 * a),
                        0.25 * (1.0 - a) * (1.0 - a), q1, qd1, qdd1);
      }
      case model::IntegratorKind::kExact: {
        StateSystem& sys = systems_[mask];
        if (nominal && sys.exact_step.size() == 0) sys.exact_step = augmented_exp(sys, h);
        if (nominal) return exact_apply(sys, sys.exact_step, fr, q, qd, ag0, ag1, h, h, q1, qd1, qdd1);
        if ((omega_max_ + rate_max_) * h <= 1.0) return exact_series(sys, fr, q, qd, ag0, ag1, h, q1, qd1, qdd1);
        return exact_apply(sys, augmented_exp(sys, h), fr, q, qd, ag0, ag1, h, h, q1, qd1, qdd1);
      }
    }
  }

  /// Newmark (alpha = 0) and Hilber-Hughes-Taylor, solved for the increment d = q1 - q:
  ///   M q1'' + (1+a) C q1' - a C q' + (1+a) K q1 - a K q = (1+a) R1 - a R0,
  ///   q1 = q + h q' + h^2 ((1/2 - b) q'' + b q1''),  q1' = q' + h ((1 - g) q'' + g q1'').
  /// (Hilber, Hughes and Taylor 1977; Newmark 1959; alpha in [-1/3, 0], g = (1 - 2a)/2,
  /// b = (1 - a)^2 / 4 for HHT.)
  void hht_step(std::uint32_t mask, const Vec& fr, const Vec& q, const Vec& qd, const Vec& qdd, double ag0,
                double ag1, double h, bool nominal, double a, double g, double b, Vec& q1, Vec& qd1, Vec& qdd1) {
    StateSystem& sys = systems_[mask];
    if (sys.diagonal) {
      // The same equations, one dof at a time (the effective stiffness is diagonal).
      const int r = sys.r;
      q1.resize(r), qd1.resize(r), qdd1.resize(r);
      for (int j = 0; j < r; ++j) {
        const double k = sys.Kr(j, j), c = sys.Cr(j, j), m = sys.mr(j);
        const double u = qd(j) / (b * h) + (0.5 / b - 1.0) * qdd(j);
        const double r1 = fr(j) - m * ag1, r0 = fr(j) - m * ag0;
        const double rhs = (1.0 + a) * r1 - a * r0 - c * qd(j) - k * q(j) + m * u -
                           (1.0 + a) * (c * (h * (1.0 - g) * qdd(j) - g * h * u));
        const double d = rhs / ((1.0 + a) * (k + g / (b * h) * c) + m / (b * h * h));
        qdd1(j) = d / (b * h * h) - u;
        qd1(j) = qd(j) + h * ((1.0 - g) * qdd(j) + g * qdd1(j));
        q1(j) = q(j) + d;
      }
      return;
    }
    const Vec u = qd / (b * h) + (0.5 / b - 1.0) * qdd;  // q1'' = d / (b h^2) - u
    const Vec r1 = fr - sys.mr * ag1, r0 = fr - sys.mr * ag0;
    Vec rhs = (1.0 + a) * r1 - a * r0 - sys.Cr * qd - sys.Kr * q;
    rhs += (sys.mr.array() * u.array()).matrix();
    rhs -= (1.0 + a) * (sys.Cr * (h * (1.0 - g) * qdd - g * h * u));
    auto effective_hht = [&] {
      Mat k = (1.0 + a) * (sys.Kr + g / (b * h) * sys.Cr);
      for (int j = 0; j < sys.r; ++j) k(j, j) += sys.mr(j) / (b * h * h);
      return k;
    };
    Vec d(sys.r);
    if (nominal) {
      if (!sys.has_full_step) {
        sys.full_step.compute(effective_hht());
        sys.has_full_step = true;
      }
      d = sys.full_step.solve(rhs);
    } else if (sys.r > 3 || !solve_small_spd(effective_hht(), rhs, d)) {
      Ldlt f(effective_hht());
      d = f.solve(rhs);
    }
    qdd1 = d / (b * h * h) - u;
    qd1 = qd + h * ((1.0 - g) * qdd + g * qdd1);
    q1 = q + d;
  }

  /// The exact step of a linear state under a_g linear over the step (the Nigam-Jennings
  /// idea for several dofs): with z = (q, q'), z' = A z + c0 + c1 s, and
  ///   exp([[A, I, 0], [0, 0, I], [0, 0, 0]] h) = [[Phi, G0, G1], ...],
  /// z(h) = Phi z0 + G0 c0 + G1 c1 (Van Loan's block exponential). This is the state at
  /// s <= h into a step of length h (E = the augmented exponential for s); accelerations
  /// at s from equilibrium.
  static void exact_apply(const StateSystem& sys, const Eigen::MatrixXd& E, const Vec& fr, const Vec& q,
                          const Vec& qd, double ag0, double ag1, double h, double s, Vec& q1, Vec& qd1, Vec& qdd1) {
    const int r = sys.r, n2 = 2 * r;
    double z0[2 * kMaxDof], c0[2 * kMaxDof], c1[2 * kMaxDof];
    for (int j = 0; j < r; ++j) {
      z0[j] = q(j), z0[r + j] = qd(j);
      c0[j] = 0.0, c0[r + j] = fr(j) / sys.mr(j) - ag0;
      c1[j] = 0.0, c1[r + j] = -(ag1 - ag0) / h;
    }
    q1.resize(r), qd1.resize(r);
    for (int i = 0; i < n2; ++i) {
      double zi = 0.0;
      for (int j = 0; j < n2; ++j) zi += E(i, j) * z0[j] + E(i, n2 + j) * c0[j] + E(i, 2 * n2 + j) * c1[j];
      (i < r ? q1(i) : qd1(i - r)) = zi;
    }
    const double ag = ag0 + (ag1 - ag0) * (s / h);
    const Vec rhs = fr - sys.mr * ag - sys.Cr * qd1 - sys.Kr * q1;
    qdd1.resize(r);
    for (int j = 0; j < r; ++j) qdd1(j) = rhs(j) / sys.mr(j);
  }

  /// Gauss-Legendre nodes and weights of the exact integrator's energy sums, per panel.
  static constexpr double kNode[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
  static constexpr double kWeight[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  /// The step is cut into panels short enough for the fastest mode (omega h_panel <= 1/2).
  int exact_panels(double h) const { return std::max(1, static_cast<int>(std::ceil(2.0 * omega_max_ * h))); }
  void ensure_exact_nodes(StateSystem& sys, double h) const {
    const int panels = exact_panels(h), nodes = 3 * panels;
    if (static_cast<int>(sys.exact_nodes.size()) == nodes) return;
    sys.exact_nodes.resize(nodes);
    for (int j = 0; j < nodes; ++j) sys.exact_nodes[j] = augmented_exp(sys, (j / 3 + kNode[j % 3]) * h / panels);
  }

  /// The same exact step by its Taylor series, for the short probe steps of event location
  /// (no matrix exponential): with z' = A z + c0 + c1 s, z(h) = sum d_k h^k / k! where
  /// d_0 = z0, d_1 = A z0 + c0, d_2 = A d_1 + c1, d_k+1 = A d_k. Used where a bound on |A|
  /// (omega_max + the largest c/m) times h is <= 1, so the terms fall at least as 1/k!;
  /// summed until two in a row no longer change the result.
  static void exact_series(const StateSystem& sys, const Vec& fr, const Vec& q, const Vec& qd, double ag0,
                           double ag1, double h, Vec& q1, Vec& qd1, Vec& qdd1) {
    const int r = sys.r;
    q1.resize(r), qd1.resize(r), qdd1.resize(r);
    if (sys.diagonal) {
      // The dofs do not interact: each one's series on its own, in scalars, with k/m and
      // c/m formed once (no division in the chain from one term to the next), summed
      // until two of its own terms in a row change nothing.
      for (int i = 0; i < r; ++i) {
        const double m = sys.mr(i), kd = sys.Kr(i, i) / m, cd = sys.Cr(i, i) / m;
        double dq = q(i), dv = qd(i), sq = dq, sv = dv;
        double scale = 1.0;  // h^k / k!
        for (int k = 0, unchanged = 0; k < 60 && unchanged < 2; ++k) {
          double nv = -(kd * dq + cd * dv);
          if (k == 0) nv += fr(i) / m - ag0;
          if (k == 1) nv += -(ag1 - ag0) / h;
          scale *= h / (k + 1);
          const double oq = sq, ov = sv;
          sq += scale * dv, sv += scale * nv;
          unchanged = k >= 1 && sq == oq && sv == ov ? unchanged + 1 : 0;
          dq = dv, dv = nv;
        }
        q1(i) = sq, qd1(i) = sv;
        qdd1(i) = (fr(i) - m * ag1 - (sys.Cr(i, i) * sv + sys.Kr(i, i) * sq)) / m;
      }
      return;
    }
    double dq[kMaxDof], dv[kMaxDof], nq[kMaxDof], nv[kMaxDof], sq[kMaxDof], sv[kMaxDof];
    for (int j = 0; j < r; ++j) dq[j] = sq[j] = q(j), dv[j] = sv[j] = qd(j);
    double scale = 1.0;  // h^k / k!
    int unchanged = 0;
    for (int k = 0; k < 60 && unchanged < 2; ++k) {
      // d_k+1 = A d_k (+ c0 for k = 0, + c1 for k = 1)
      bool same = true;
      for (int i = 0; i < r; ++i) {
        double f = 0.0;
        if (sys.diagonal) {
          f = sys.Kr(i, i) * dq[i] + sys.Cr(i, i) * dv[i];
        } else {
          for (int j = 0; j < r; ++j) f += sys.Kr(i, j) * dq[j] + sys.Cr(i, j) * dv[j];
        }
        nq[i] = dv[i];
        nv[i] = -f / sys.mr(i);
        if (k == 0) nv[i] += fr(i) / sys.mr(i) - ag0;
        if (k == 1) nv[i] += -(ag1 - ag0) / h;
      }
      scale *= h / (k + 1);
      for (int i = 0; i < r; ++i) {
        const double oq = sq[i], ov = sv[i];
        sq[i] += scale * nq[i], sv[i] += scale * nv[i];
        same = same && sq[i] == oq && sv[i] == ov;
        dq[i] = nq[i], dv[i] = nv[i];
      }
      unchanged = k >= 1 && same ? unchanged + 1 : 0;
    }
    for (int i = 0; i < r; ++i) q1(i) = sq[i], qd1(i) = sv[i];
    for (int i = 0; i < r; ++i) {
      double f = fr(i) - sys.mr(i) * ag1;
      for (int j = 0; j < r; ++j) f -= sys.Cr(i, j) * sv[j] + sys.Kr(i, j) * sq[j];
      qdd1(i) = f / sys.mr(i);
    }
  }

  static Eigen::MatrixXd augmented_exp(const StateSystem& sys, double h) {
    const int r = sys.r, n2 = 2 * r;
    if (sys.diagonal && r > 1) {
      // The dofs do not interact: the augmented matrix is block diagonal under a
      // permutation, one 6 x 6 block (q_j, q_j', and their two load entries) per dof, and
      // so is its exponential.
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(3 * n2, 3 * n2);
      for (int j = 0; j < r; ++j) {
        Eigen::Matrix<double, 6, 6> b = Eigen::Matrix<double, 6, 6>::Zero();
        b(0, 1) = 1.0;
        b(1, 0) = -sys.Kr(j, j) / sys.mr(j);
        b(1, 1) = -sys.Cr(j, j) / sys.mr(j);
        b(0, 2) = b(1, 3) = b(2, 4) = b(3, 5) = 1.0;
        const Eigen::Matrix<double, 6, 6> e = (b * h).exp();
        const int at[6] = {j, r + j, n2 + j, n2 + r + j, 2 * n2 + j, 2 * n2 + r + j};
        for (int a = 0; a < 6; ++a)
          for (int c = 0; c < 6; ++c) E(at[a], at[c]) = e(a, c);
      }
      return E;
    }
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(3 * n2, 3 * n2);
    for (int i = 0; i < r; ++i) {
      B(i, r + i) = 1.0;
      for (int j = 0; j < r; ++j) {
        B(r + i, j) = -sys.Kr(i, j) / sys.mr(i);
        B(r + i, r + j) = -sys.Cr(i, j) / sys.mr(i);
      }
    }
    for (int i = 0; i < n2; ++i) B(i, n2 + i) = 1.0, B(n2 + i, 2 * n2 + i) = 1.0;
    return (B * h).exp();
  }

  /// Reduced dof j of a diagonal state's Wilson step (Khat diagonal: dof by dof).
  static void wilson_dof(const StateSystem& sys, int j, const WilsonCoef& c, double ag_theta, double fr, double q,
                         double qd, double qdd, double& q1, double& qd1, double& qdd1) {
    const double k = sys.Kr(j, j), cj = sys.Cr(j, j), m = sys.mr(j);
    const double rhs = fr - m * ag_theta - k * q + m * (c.a2 * qd + 2.0 * qdd) + cj * (2.0 * qd + c.a3 * qdd);
    const double d = rhs / (k + c.a1 * cj + c.a0 * m);
    qdd1 = c.a4 * d + c.a5 * qd + c.a6 * qdd;
    qd1 = qd + c.a7 * (qdd1 + qdd);
    q1 = q + c.h * qd + c.a8 * (qdd1 + 2.0 * qdd);
  }

  /// One Wilson-theta step of length h (total form).
  void wilson_step(std::uint32_t mask, const Vec& fr, const Vec& q, const Vec& qd, const Vec& qdd, double ag0,
                   double ag1, double h, bool nominal, Vec& q1, Vec& qd1, Vec& qdd1) {
    StateSystem& sys = systems_[mask];
    const WilsonCoef c(s_.theta, h);
    const double ag_theta = ag0 + s_.theta * (ag1 - ag0);
    if (sys.diagonal) {
      // The same equations, one dof at a time (Khat is diagonal).
      const int r = sys.r;
      q1.resize(r), qd1.resize(r), qdd1.resize(r);
      for (int j = 0; j < r; ++j)
        wilson_dof(sys, j, c, ag_theta, fr(j), q(j), qd(j), qdd(j), q1(j), qd1(j), qdd1(j));
      return;
    }
    // The total form solved for its increment d = q(t + theta h) - q(t):
    //   Khat d = R(t + theta h) - K q + M (a2 q' + 2 q'') + C (2 q' + a3 q''),
    // which is Bathe's Khat q_theta = R_hat less Khat q, exact in arithmetic but free of
    // the cancellation of the a0 M q terms that would ruin very short sub-steps.
    Vec rhs = fr - sys.mr * ag_theta - sys.Kr * q;
    rhs += (sys.mr.array() * (c.a2 * qd + 2.0 * qdd).array()).matrix();
    rhs += sys.Cr * (2.0 * qd + c.a3 * qdd);
    Vec d(sys.r);
    if (nominal) {
      if (!sys.has_full_step) {
        sys.full_step.compute(effective(sys, c));
        sys.has_full_step = true;
      }
      d = sys.full_step.solve(rhs);
    } else if (sys.r > 3 || !solve_small_spd(effective(sys, c), rhs, d)) {
      Ldlt f(effective(sys, c));
      d = f.solve(rhs);
    }
    qdd1 = c.a4 * d + c.a5 * qd + c.a6 * qdd;
    qd1 = qd + c.a7 * (qdd1 + qdd);
    q1 = q + h * qd + c.a8 * (qdd1 + 2.0 * qdd);
  }

  static Mat effective(const StateSystem& sys, const WilsonCoef& c) {
    Mat k = sys.Kr + c.a1 * sys.Cr;
    for (int j = 0; j < sys.r; ++j) k(j, j) += c.a0 * sys.mr(j);
    return k;
  }

  // ---- switching functions: >= 0 while the state `mask` is valid ------------------
  double gap_u(const model::GapSpring& g, const Vec& x) const {
    return (g.a != kGround ? x(g.a) : 0.0) - (g.b != kGround ? x(g.b) : 0.0);
  }
  double gap_ud(const model::GapSpring& g, const Vec& v) const { return gap_u(g, v); }

  double gap_engage(const model::GapSpring& g, const Kin& k) const {
    const double u = gap_u(g, k.x) - g.gap_m;
    if (!g.compression_only) return u;
    return std::min(u, damper_force_length(g, u, gap_ud(g, k.v)));
  }
  /// The damper's force k u + c u' in metres (divided by k, or by c x 1 s for a damper
  /// without a spring), so one tolerance serves; exactly u where c = 0.
  static double damper_force_length(const model::GapSpring& g, double u, double ud) {
    if (g.stiffness_N_per_m > 0.0) return u + (g.damping_N_s_per_m / g.stiffness_N_per_m) * ud;
    return g.damping_N_s_per_m > 0.0 ? ud : 0.0;
  }

  /// Contact force of stuck pair i (> 0: compressive), from the full residual.
  double contact_force(std::uint32_t mask, const Kin& k, double t, int pair) const {
    return contact_force_with(mask, k, ag_(t), pair);
  }
  double contact_force_with(std::uint32_t mask, const Kin& k, double ag, int pair) const {
    const StateSystem& sys = systems_[mask];
    // residual r = M a + C v + K x - f + M 1 a_g = G lambda, G columns e_b - e_a.
    Vec res = sys.C.lazyProduct(k.v) + sys.K.lazyProduct(k.x) - sys.f;
    for (int i = 0; i < n_; ++i) res(i) += mass_[i] * (k.a(i) + ag);
    int idx[kMaxDof];
    int ns = 0;
    int self = -1;
    for (int i = 0; i < static_cast<int>(m_.impacts.size()); ++i)
      if (bit(mask, switch_bit(SwitchKind::kStick, i))) {
        if (i == pair) self = ns;
        idx[ns++] = i;
      }
    if (ns == 1) {
      // One stuck pair: G = e_b - e_a, G^T G = 2 (a pair joins two distinct dofs).
      const auto& p = m_.impacts[pair];
      return 0.5 * (res(p.b) - res(p.a));
    }
    Mat G = Mat::Zero(n_, ns);
    for (int j = 0; j < ns; ++j) {
      G(m_.impacts[idx[j]].a, j) -= 1.0;
      G(m_.impacts[idx[j]].b, j) += 1.0;
    }
    const Mat gtg = G.transpose() * G;
    const Vec lambda = gtg.ldlt().solve(G.transpose() * res);
    return lambda(self);
  }

  double switch_value(std::uint32_t mask, int i, const Kin& k, double t) const {
    const Switch& sw = switches_[i];
    const bool on = bit(mask, i);
    switch (sw.kind) {
      case SwitchKind::kGap: {
        const double e = gap_engage(m_.gaps[sw.index], k);
        return on ? e : -e;
      }
      case SwitchKind::kSoil: {
        const double x = k.x(m_.ground_springs[sw.index].dof);
        return on ? -x : x;
      }
      case SwitchKind::kStick: {
        if (on) return contact_force(mask, k, t, sw.index);
        const auto& p = m_.impacts[sw.index];
        return p.gap_m - (k.x(p.a) - k.x(p.b));
      }
    }
    return 0.0;
  }
  /// The rounding of switch i's function on states k0 and k1: 4 eps times the magnitudes
  /// it is the difference of (positions, and a compression-only damper's velocity term);
  /// 0 (none known) for a stuck pair's contact force.
  double switch_noise(std::uint32_t mask, int i, const Kin& k0, const Kin& k1) const {
    const Switch& sw = switches_[i];
    constexpr double kEps4 = 4.0 * std::numeric_limits<double>::epsilon();
    auto size = [](const Vec& y, int a, int b) {
      return (a != kGround ? std::abs(y(a)) : 0.0) + (b != kGround ? std::abs(y(b)) : 0.0);
    };
    auto pair = [&](int a, int b, double gap) {
      return kEps4 * (std::max(size(k0.x, a, b), size(k1.x, a, b)) + std::abs(gap));
    };
    switch (sw.kind) {
      case SwitchKind::kGap: {
        const auto& g = m_.gaps[sw.index];
        double noise = pair(g.a, g.b, g.gap_m);
        if (g.compression_only) {
          // min(u, u + (c/k) u'), or min(u, u') for a damper without a spring.
          const double w = g.stiffness_N_per_m > 0.0 ? g.damping_N_s_per_m / g.stiffness_N_per_m
                           : g.damping_N_s_per_m > 0.0 ? 1.0 : 0.0;
          noise += kEps4 * w * std::max(size(k0.v, g.a, g.b), size(k1.v, g.a, g.b));
        }
        return noise;
      }
      case SwitchKind::kSoil:
        return pair(m_.ground_springs[sw.index].dof, kGround, 0.0);
      case SwitchKind::kStick: {
        if (bit(mask, i)) return 0.0;
        const auto& p = m_.impacts[sw.index];
        return pair(p.a, p.b, p.gap_m);
      }
    }
    return 0.0;
  }
  double tolerance(std::uint32_t mask, int i) const {
    const Switch& sw = switches_[i];
    if (sw.kind == SwitchKind::kStick && bit(mask, i)) return force_tol_;
    return kPositionTol;
  }

  // ---- energies -------------------------------------------------------------------
  double strain(std::uint32_t mask, const Vec& x) const {
    double e = 0.0;
    for (int i = 0; i < static_cast<int>(m_.ground_springs.size()); ++i) {
      const auto& g = m_.ground_springs[i];
      const int b = switch_bit(SwitchKind::kSoil, i);
      const bool neg = b >= 0 ? bit(mask, b) : false;
      const double k = neg ? g.stiffness_neg_N_per_m : g.stiffness_pos_N_per_m;
      e += 0.5 * k * x(g.dof) * x(g.dof);
    }
    for (int i = 0; i < static_cast<int>(m_.gaps.size()); ++i) {
      if (!bit(mask, switch_bit(SwitchKind::kGap, i))) continue;
      const double u = gap_u(m_.gaps[i], x) - m_.gaps[i].gap_m;
      e += 0.5 * m_.gaps[i].stiffness_N_per_m * u * u;
    }
    return e;
  }
  double kinetic(const Vec& v) const { return kinetic_of([&](int i) { return v(i); }); }
  /// Sum over the dofs of m_i v_i^2 / 2, v_i = v_of(i).
  template <class V>
  double kinetic_of(V&& v_of) const {
    double e = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double v = v_of(i);
      e += 0.5 * mass_[i] * v * v;
    }
    return e;
  }
  double deck_energy(const Kin& k) const {
    const int d = m_.deck;
    double e = 0.5 * mass_[d] * k.v(d) * k.v(d);
    for (const auto& g : m_.ground_springs)
      if (g.dof == d) e += 0.5 * g.stiffness_pos_N_per_m * k.x(d) * k.x(d);
    return e;
  }
  /// Power of the pier and soil dashpots, and of the engaged gap dampers.
  double dashpot_power(const Vec& v) const {
    double p = 0.0;
    for (const auto& d : m_.ground_dashpots) p += d.damping_N_s_per_m * v(d.dof) * v(d.dof);
    return p;
  }
  double damper_power(std::uint32_t mask, const Vec& v) const {
    double p = 0.0;
    for (int i = 0; i < static_cast<int>(m_.gaps.size()); ++i) {
      if (!bit(mask, switch_bit(SwitchKind::kGap, i))) continue;
      const double ud = gap_ud(m_.gaps[i], v);
      p += m_.gaps[i].damping_N_s_per_m * ud * ud;
    }
    return p;
  }
  double input_power(const Vec& v, double ag) const {
    double s = 0.0;
    for (int i = 0; i < n_; ++i) s += mass_[i] * v(i);
    return -s * ag;
  }

  // ---- event handling ---------------------------------------------------------------
  void apply_switch(std::uint32_t& mask, int i, Kin& k, double t, RunResult& out);
  void impact(std::uint32_t& mask, int i, Kin& k, double t, RunResult& out);
  bool try_stick(std::uint32_t& mask, int i, Kin& k, double t);

  /// One history row of the state k at t; energy_ is current (track() or the kernel's
  /// write-back has just set its kinetic and strain parts from k).
  void record(const Kin& k, double t, RunResult& out) {
    if (s_.history_sink) {
      s_.history_sink->row(t, k.x.data(), k.v.data(), deck_energy(k), energy_);
      return;
    }
    History& h = out.history;
    h.t_s.push_back(t);
    for (int i = 0; i < n_; ++i) h.x_m.push_back(k.x(i)), h.v_m_s.push_back(k.v(i));
    h.deck_energy_J.push_back(deck_energy(k));
    h.energy.push_back(energy_);
  }

  void track(const Kin& k, double t, std::uint32_t mask, RunResult& out) {
    const double x = k.x(m_.deck);
    if (!std::isfinite(x) || !std::isfinite(k.v(m_.deck)))
      throw NumericalError("the deck's state is no longer finite", t);
    note_peak(x, t, out);
    if (track_) note_state(mask, k);
    energy_.kinetic_J = kinetic(k.v);
    energy_.strain_J = strain(mask, k.x);
    out.max_abs_input_J = std::max(out.max_abs_input_J, std::abs(energy_.input_J));
    max_residual_ = std::max(max_residual_, std::abs(energy_.residual_J()));
  }

  static constexpr double kPositionTol = 1e-13;  ///< m
  static constexpr int kMaxEventsPerStep = 2000;
  /// Rebounds whose whole remaining chatter would last less than this become contact.
  static constexpr double kChatterTime = 1e-7;  ///< s

  const model::Model& m_;
  motion::Excitation ag_;
  /// The record on the kernels' step grid: p[j] = ag_((n + j m) dt) for j < avail, so a
  /// kernel step reads one value instead of interpolating the record (the same values:
  /// Excitation::sample). From the caller's sampled record (SolverSettings::sampled_ag)
  /// where it is for this dt, else from one of the engine's two blocks (steps of dt, and
  /// macro steps), each filled with up to kGridBlock values at a time, as far as `last`.
  static constexpr long kGridBlock = 1024;
  static constexpr long kSharedBlock = 65536;  ///< of the caller's sampled record at a time
  struct GridBlock {
    std::array<double, kGridBlock> ag;  ///< (not cleared: only the first `count` are read)
    long first = 0, stride = 0, count = 0;  ///< stride 0: empty
  };
  GridBlock grid_[2];
  const double* grid_from(long n, long m, long last, long& avail) {
    core::check_stop();  // (at most every kSharedBlock steps: the kernels' only check)
    const auto& shared = s_.sampled_ag;
    if (m == 1 && s_.sampled_dt_s == s_.dt_s && n < static_cast<long>(shared.size())) {
      avail = std::min(static_cast<long>(shared.size()) - n, kSharedBlock);
      return shared.data() + n;
    }
    GridBlock& b = grid_[m == 1 ? 0 : 1];
    const long j = n - b.first;
    if (m != b.stride || j < 0 || j % m != 0 || j / m >= b.count) {
      b.first = n, b.stride = m, b.count = std::min(kGridBlock, std::max(1L, (last - n) / m + 1));
      ag_.sample(s_.dt_s, n, m, b.count, b.ag.data());
      avail = b.count;
      return b.ag.data();
    }
    avail = b.count - j / m;
    return b.ag.data() + j / m;
  }
  SolverSettings s_;
  int n_;
  double duration_;
  std::vector<Switch> switches_;
  std::vector<int> bit_of_[3];  ///< switch_bit's table, by SwitchKind
  std::vector<StateSystem> systems_;
  Vec mass_;
  double force_tol_ = 0.0;
  double omega_max_ = 0.0;  ///< fastest circular frequency over the contact states, rad/s
  double rate_max_ = 0.0;   ///< Gershgorin bound on the largest c/m over the contact states, 1/s
  Energy energy_;
  double max_residual_ = 0.0;
  /// SolverSettings::track_extremes: each dof's displacement (the deck's aside: DeckExtremes)
  /// and velocity, and each gap's |u'| while engaged.
  bool track_ = false;
  std::vector<Range> x_range_, v_range_;
  std::vector<double> gap_rate_;
  int impacts_this_step_ = 0;
  std::vector<std::unique_ptr<Recurrence>> fast_;  ///< per contact state, built on first visit
  /// Where the step is sub-stepped for the stiffest state only: each state's kernel takes
  /// macro_[mask] sub-steps at once (a step that state's own time scales allow), with its
  /// recurrence for that length in coarse_.
  std::vector<int> macro_;
  std::vector<std::unique_ptr<Recurrence>> coarse_;

  void build_recurrence(std::uint32_t mask, Recurrence& f, double h, bool nominal);
  long fast_steps(std::uint32_t mask, Kin& k, double& t, long n, long n_end, RunResult& out);
  long fast_shape(const Recurrence& f, int m, std::uint32_t mask, Kin& k, double& t, long n, long n_end,
                  RunResult& out);
  template <int R, int S, bool E>
  long fast_run(const Recurrence& f, int m, std::uint32_t mask, Kin& k, double& t, long n, long n_end,
                RunResult& out);
  void build_lanes(Recurrence& f);
  template <int R, bool Exact, int Deck>
  long fast_run_lanes(const Recurrence& f, int m, std::uint32_t mask, Kin& k, double& t, long n, long n_end,
                      RunResult& out);
#if BRIDGEPOUND_AVX_LANES
  template <int R, bool Exact, int Deck>
  [[gnu::target("avx")]] long fast_lanes_avx(const Recurrence& f, int m, std::uint32_t mask, Kin& k, double& t,
                                             long n, long n_end, RunResult& out);
  template <int R, bool Exact, int Deck>
  [[gnu::target("avx512f,avx512vl")]] long fast_lanes_avx512(const Recurrence& f, int m, std::uint32_t mask, Kin& k,
                                                             double& t, long n, long n_end, RunResult& out);
#endif
  template <bool Exact, bool Combine, bool Damp, bool Track>
  long fast_run_1dof(const Recurrence& f, int m, std::uint32_t mask, Kin& k, double& t, long n, long n_end,
                     RunResult& out);
  /// A kernel run's extremes of each reduced dof's q and q' (and each engaged gap's rate, by
  /// its Recurrence::gap_w) into the engine's, full dof by full dof: x_i = q + s0_i.
  void merge_kernel_ranges(std::uint32_t mask, const Range* q, const Range* v, const Range* gaps,
                           const Recurrence& f);
  /// fast_run's step from y to y1 into its ranges (track_extremes).
  template <int R>
  void track_step(std::uint32_t mask, const Recurrence& f, const double* y, const double* y1, double t, double h,
                  Range* q, Range* v, Range* gaps);
  // ---- a first kernel run shared among analyses (SharedStart) ----------------------
  /// SolverSettings::shared_start where this analysis may use it from `mask`, the initial
  /// state: no history, and every gap open (no damper acts).
  SharedStart* shared_start(std::uint32_t mask) const {
    if (!s_.shared_start || s_.record_history || track_) return nullptr;
    for (int i = 0; i < static_cast<int>(switches_.size()); ++i)
      if (switches_[i].kind == SwitchKind::kGap && bit(mask, i)) return nullptr;
    return s_.shared_start;
  }
  void start_key(std::uint32_t mask, const Kin& k, SharedStart::State& st) const {
    const bool exact = s_.integrator == model::IntegratorKind::kExact;
    st.dt_s = s_.dt_s;
    st.macro = macro_.empty() ? 1 : macro_[mask];
    st.integrator = static_cast<int>(s_.integrator);
    st.series_rate = exact ? omega_max_ + rate_max_ : 0.0;
    for (int i = 0; i < n_; ++i) st.initial[i] = k.x(i), st.initial[n_ + i] = k.v(i);
  }
  /// What the kernel run changed, into st (key set) and back.
  void capture(const Kin& k, double t, long n, const RunResult& out, SharedStart::State& st) const {
    st.n = n, st.t_s = t;
    for (int i = 0; i < n_; ++i) st.xva[i] = k.x(i), st.xva[n_ + i] = k.v(i), st.xva[2 * n_ + i] = k.a(i);
    st.energy = energy_;
    st.max_residual_J = max_residual_, st.max_abs_input_J = out.max_abs_input_J;
    st.deck_max_x_m = out.deck_max_x_m, st.deck_min_x_m = out.deck_min_x_m;
    st.deck_peak_abs_x_m = out.deck_peak_abs_x_m, st.deck_peak_time_s = out.deck_peak_time_s;
    st.wide_kernel_steps = out.wide_kernel_steps;
  }
  void resume(const SharedStart::State& st, Kin& k, double& t, long& n, RunResult& out) {
    n = st.n, t = st.t_s;
    for (int i = 0; i < n_; ++i) k.x(i) = st.xva[i], k.v(i) = st.xva[n_ + i], k.a(i) = st.xva[2 * n_ + i];
    energy_ = st.energy;
    max_residual_ = st.max_residual_J, out.max_abs_input_J = st.max_abs_input_J;
    out.deck_max_x_m = st.deck_max_x_m, out.deck_min_x_m = st.deck_min_x_m;
    out.deck_peak_abs_x_m = st.deck_peak_abs_x_m, out.deck_peak_time_s = st.deck_peak_time_s;
    out.wide_kernel_steps = st.wide_kernel_steps;
  }

  /// A kernel's reduced state z = (q, q', q''), r values each, in full coordinates.
  void expand_reduced(const StateSystem& sys, int r, const double* z, Kin& k) const {
    k.x.resize(n_), k.v.resize(n_), k.a.resize(n_);
    for (int i = 0; i < n_; ++i) {
      const int j = sys.group[i];
      k.x(i) = z[j] + sys.s0(i), k.v(i) = z[r + j], k.a(i) = z[2 * r + j];
    }
  }
  /// A kernel's state z and energy sums back into k and energy_; for a history row also
  /// the kinetic and strain energy from k (on leaving the kernel the general step's
  /// track() sets them before anything reads them).
  void kernel_write_back(std::uint32_t mask, int r, const double* z, double e_in, double e_dash, double e_damp,
                         double max_res, double max_in, Kin& k, RunResult& out, bool for_record) {
    energy_.input_J = e_in, energy_.damping_J = e_dash, energy_.equivalent_damper_J = e_damp;
    max_residual_ = max_res, out.max_abs_input_J = max_in;
    const StateSystem& sys = systems_[mask];
    expand_reduced(sys, r, z, k);
    if (for_record) {
      // From z, not from the values just stored in k.v: paired loads of those would wait
      // for the stores to retire (no store forwarding across two stores).
      energy_.kinetic_J = kinetic_of([&](int i) { return z[r + sys.group[i]]; });
      energy_.strain_J = strain(mask, k.x);
    }
  }
  /// The exact integrator's kernels: a step from z0 to z1 over [t, t + h] in which the
  /// deck's velocity changes sign (rare: twice a period) has its extreme found by root
  /// finding through the general path, the kernel's extremes handed over and back.
  void kernel_interior_peak(std::uint32_t mask, int r, const double* z0, const double* z1, double t, double h,
                            DeckExtremes& ext, RunResult& out) {
    Kin k0, k1;
    expand_reduced(systems_[mask], r, z0, k0);
    expand_reduced(systems_[mask], r, z1, k1);
    ext.to(out);
    interior_peak(mask, k0, k1, t, h, out);
    ext = DeckExtremes(out);
  }
};

bool Engine::try_stick(std::uint32_t& mask, int i, Kin& k, double t) {
  const std::uint32_t stuck = mask | (1u << i);
  Kin trial = k;
  equilibrium(stuck, trial, t);
  // Stick unless the bodies would pull apart: a contact force of zero (to the tolerance
  // that ends a contact) counts as pressing, so touching bodies that start to press at rest
  // (a gap of 0 at t = 0) stick instead of colliding at zero speed again and again.
  if (contact_force(stuck, trial, t, switches_[i].index) < -force_tol_) return false;
  mask = stuck;
  // Project onto the constraint so the separation is zero to rounding.
  const StateSystem& sys = systems_[mask];
  const Vec q = reduce(sys, k.x), qd = reduce(sys, k.v);
  Kin proj;
  expand(sys, q, qd, Vec::Zero(sys.r), proj);
  k.x = proj.x;
  k.v = proj.v;
  return true;
}

void Engine::impact(std::uint32_t& mask, int i, Kin& k, double t, RunResult& out) {
  // The colliding bodies are the groups of masses that move together in this state: a
  // deck already in persistent contact with one abutment hits the other with both masses.
  const auto& p = m_.impacts[switches_[i].index];
  const StateSystem& sys = systems_[mask];
  const int ga = sys.group[p.a], gb = sys.group[p.b];
  const double ma = sys.mr(ga), mb = sys.mr(gb);
  auto kick = [&](Kin& state, int group, double dv) {
    for (int j = 0; j < n_; ++j)
      if (sys.group[j] == group) state.v(j) += dv;
  };
  const int abut = p.a == m_.deck ? p.b : p.a;
  const int deck = m_.deck;
  Event ev;
  ev.t_s = t;
  ev.side = p.side;
  ev.kind = EventKind::kImpact;
  const double w = k.v(p.a) - k.v(p.b);  // closing speed
  ev.closing_speed_m_s = w;
  ev.deck_v_before_m_s = k.v(deck);
  ev.abut_v_before_m_s = k.v(abut);
  const double vd_before = k.v(deck);
  if (w > 0.0) {
    const double e = p.restitution;
    kick(k, ga, -(1.0 + e) * mb / (ma + mb) * w);
    kick(k, gb, (1.0 + e) * ma / (ma + mb) * w);
    ev.dissipated_J = (1.0 - e * e) * ma * mb * w * w / (2.0 * (ma + mb));
    ev.deck_loss_J = 0.5 * mass_[deck] * (vd_before * vd_before - k.v(deck) * k.v(deck));
  }
  ev.deck_v_after_m_s = k.v(deck);
  ev.abut_v_after_m_s = k.v(abut);
  energy_.impact_dissipated_J += ev.dissipated_J;
  energy_.deck_impact_loss_J += ev.deck_loss_J;
  (p.side == model::Side::kLeft ? out.impacts_left : out.impacts_right) += 1;
  out.events.push_back(ev);
  ++impacts_this_step_;

  // Persistent contact: e = 0, or rebounds that would die away within a tiny time
  // (chatter), become one body while the contact force is compressive.
  const double ws = -(k.v(p.a) - k.v(p.b));  // separating speed after the impact
  bool collapse = p.restitution == 0.0 || ws <= 0.0 || impacts_this_step_ > kMaxEventsPerStep / 2;
  if (!collapse) {
    Kin free = k;
    equilibrium(mask, free, t);
    const double dd = -(free.a(p.a) - free.a(p.b));  // separation acceleration
    if (dd < 0.0) {
      const double t_next = 2.0 * ws / -dd;
      const double t_chatter = t_next / (1.0 - p.restitution + 1e-300);
      // An absolute threshold, the same at every dt: a threshold tied to dt would resolve
      // more of each chatter at finer steps and make the impact sequence converge at first
      // order only.
      collapse = t_chatter < kChatterTime;
    }
  }
  if (!collapse) return;
  const Kin before = k;
  std::uint32_t m2 = mask;
  // Plastic collapse of the remaining relative velocity, then stick if pressed together.
  const double wr = k.v(p.a) - k.v(p.b);
  Kin plastic = k;
  kick(plastic, ga, -mb / (ma + mb) * wr);
  kick(plastic, gb, ma / (ma + mb) * wr);
  if (!try_stick(m2, i, plastic, t)) return;
  Event c;
  c.t_s = t;
  c.side = p.side;
  c.kind = EventKind::kContactBegin;
  c.closing_speed_m_s = wr;
  c.deck_v_before_m_s = before.v(deck);
  c.abut_v_before_m_s = before.v(abut);
  c.deck_v_after_m_s = plastic.v(deck);
  c.abut_v_after_m_s = plastic.v(abut);
  c.dissipated_J = kinetic(before.v) - kinetic(plastic.v);
  c.deck_loss_J = 0.5 * mass_[deck] * (before.v(deck) * before.v(deck) - plastic.v(deck) * plastic.v(deck));
  energy_.impact_dissipated_J += c.dissipated_J;
  energy_.deck_impact_loss_J += c.deck_loss_J;
  out.events.push_back(c);
  mask = m2;
  k = plastic;
}

void Engine::apply_switch(std::uint32_t& mask, int i, Kin& k, double t, RunResult& out) {
  const Switch& sw = switches_[i];
  switch (sw.kind) {
    case SwitchKind::kGap: {
      const auto& g = m_.gaps[sw.index];
      const bool engaging = !bit(mask, i);
      // A compression-only damper that goes slack while compressed drops its spring
      // energy (and takes it back when it re-engages): booked to the damper. Without
      // damping it goes slack at u = 0, where the located state's u is rounding only.
      const double u = gap_u(g, k.x) - g.gap_m;
      if (g.compression_only && g.damping_N_s_per_m > 0.0 && u > 0.0) {
        const double es = 0.5 * g.stiffness_N_per_m * u * u;
        energy_.equivalent_damper_J += engaging ? -es : es;
      }
      mask ^= 1u << i;
      Event ev;
      ev.t_s = t;
      ev.side = g.side;
      ev.kind = engaging ? EventKind::kClose : EventKind::kOpen;
      ev.closing_speed_m_s = gap_ud(g, k.v);
      ev.deck_v_before_m_s = ev.deck_v_after_m_s = k.v(m_.deck);
      out.events.push_back(ev);
      if (engaging) (g.side == model::Side::kLeft ? out.closures_left : out.closures_right) += 1;
      break;
    }
    case SwitchKind::kSoil:
      mask ^= 1u << i;
      break;
    case SwitchKind::kStick: {
      const auto& p = m_.impacts[sw.index];
      if (bit(mask, i)) {
        mask ^= 1u << i;  // contact force reached zero: part
        Event ev;
        ev.t_s = t;
        ev.side = p.side;
        ev.kind = EventKind::kContactEnd;
        const int abut = p.a == m_.deck ? p.b : p.a;
        ev.deck_v_before_m_s = ev.deck_v_after_m_s = k.v(m_.deck);
        ev.abut_v_before_m_s = ev.abut_v_after_m_s = k.v(abut);
        out.events.push_back(ev);
      } else {
        impact(mask, i, k, t, out);
      }
      break;
    }
  }
}

void Engine::build_recurrence(std::uint32_t mask, Recurrence& f, double h, bool nominal) {
  StateSystem& sys = systems_[mask];
  const int r = sys.r, N = 3 * r;
  const bool exact = s_.integrator == model::IntegratorKind::kExact;
  if (exact && !nominal) return;  // the exact integrator is never sub-stepped
  if (r > kFastMaxR || static_cast<int>(switches_.size()) > kFastMaxSwitches) return;
  if (exact && 3 * exact_panels(h) > kFastMaxNodes) return;
  f.r = r;
  const Vec zero = Vec::Zero(r);
  // Unit state j (j < 0: none) as (q, q', q'').
  auto unit = [&](int j, Vec& q, Vec& qd, Vec& qdd) {
    q = zero, qd = zero, qdd = zero;
    if (j >= 0) (j < r ? q(j) : j < 2 * r ? qd(j - r) : qdd(j - 2 * r)) = 1.0;
  };
  Vec q, qd, qdd, q1, qd1, qdd1;
  auto store = [&](double* out) {
    for (int i = 0; i < r; ++i) out[i] = q1(i), out[r + i] = qd1(i), out[2 * r + i] = qdd1(i);
  };
  double col[kFastMaxN];
  for (int j = 0; j < N; ++j) {
    unit(j, q, qd, qdd);
    reduced_step(mask, zero, q, qd, qdd, 0.0, 0.0, h, nominal, q1, qd1, qdd1);
    store(col);
    for (int i = 0; i < N; ++i) f.At[j][i] = col[i];
  }
  f.decoupled = true;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i)
      if (i % r != j % r && f.At[j][i] != 0.0) f.decoupled = false;
  unit(-1, q, qd, qdd);
  reduced_step(mask, zero, q, qd, qdd, 1.0, 0.0, h, nominal, q1, qd1, qdd1);
  store(f.b0);
  reduced_step(mask, zero, q, qd, qdd, 0.0, 1.0, h, nominal, q1, qd1, qdd1);
  store(f.b1);
  reduced_step(mask, sys.fr, q, qd, qdd, 0.0, 0.0, h, nominal, q1, qd1, qdd1);
  store(f.c);

  if (exact) {
    ensure_exact_nodes(sys, h);
    const int panels = exact_panels(h);
    f.nodes = 3 * panels;
    std::memset(f.node_v, 0, sizeof f.node_v);
    for (int nd = 0; nd < f.nodes; ++nd) {
      f.node_frac[nd] = (nd / 3 + kNode[nd % 3]) / panels;
      f.node_weight[nd] = kWeight[nd % 3] * h / panels;
      const double s = f.node_frac[nd] * h;
      for (int j = -3; j < N; ++j) {  // -3, -2: a_g0, a_g1; -1: the constant
        unit(j, q, qd, qdd);
        const double ag0 = j == -3 ? 1.0 : 0.0, ag1 = j == -2 ? 1.0 : 0.0;
        exact_apply(sys, sys.exact_nodes[nd], j == -1 ? sys.fr : zero, q, qd, ag0, ag1, h, s, q1, qd1, qdd1);
        const int c = j >= 0 ? j : N + 3 + j;
        for (int i = 0; i < r; ++i) f.node_v[nd][c][i] = qd1(i);
      }
      for (int c = 0; c < N; ++c)
        for (int i = 0; i < r; ++i)
          if (i != c % r && f.node_v[nd][c][i] != 0.0) f.decoupled = false;
    }
  }

  f.deck = sys.group[m_.deck];
  f.deck_off = sys.s0(m_.deck);
  for (int j = 0; j < r; ++j) f.mr[j] = sys.mr(j);
  for (const auto& d : m_.ground_dashpots) f.dash[sys.group[d.dof]] += d.damping_N_s_per_m;
  for (int j = 0; j < r; ++j) f.Q[r + j][r + j] = 0.5 * sys.mr(j);
  auto add_strain = [&](double k, int a, int b, double off) {
    double w[kFastMaxR] = {};
    if (a != kGround) w[sys.group[a]] += 1.0, off += sys.s0(a);
    if (b != kGround) w[sys.group[b]] -= 1.0, off -= sys.s0(b);
    for (int i = 0; i < r; ++i) {
      for (int j = 0; j < r; ++j) f.Q[i][j] += 0.5 * k * w[i] * w[j];
      f.l[i] += k * off * w[i];
    }
    f.e0 += 0.5 * k * off * off;
  };
  for (int i = 0; i < static_cast<int>(m_.ground_springs.size()); ++i) {
    const auto& g = m_.ground_springs[i];
    const int b = switch_bit(SwitchKind::kSoil, i);
    const double k = b >= 0 && bit(mask, b) ? g.stiffness_neg_N_per_m : g.stiffness_pos_N_per_m;
    add_strain(k, g.dof, kGround, 0.0);
  }
  for (int i = 0; i < static_cast<int>(m_.gaps.size()); ++i) {
    if (!bit(mask, switch_bit(SwitchKind::kGap, i))) continue;
    const auto& g = m_.gaps[i];
    f.gap_index[f.ngap] = i;
    if (g.a != kGround) f.gap_w[f.ngap][sys.group[g.a]] += 1.0;
    if (g.b != kGround) f.gap_w[f.ngap][sys.group[g.b]] -= 1.0;
    ++f.ngap;
    add_strain(g.stiffness_N_per_m, g.a, g.b, -g.gap_m);
    if (g.damping_N_s_per_m == 0.0) continue;
    double w[kFastMaxR] = {};
    if (g.a != kGround) w[sys.group[g.a]] += 1.0;
    if (g.b != kGround) w[sys.group[g.b]] -= 1.0;
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < r; ++j) f.D[i][j] += g.damping_N_s_per_m * w[i] * w[j];
    f.has_dampers = true;
  }

  f.strain_diagonal = true;
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < r; ++j)
      if (i != j && f.Q[i][j] != 0.0) f.strain_diagonal = false;

  // Switching functions as forms, found by evaluating them on unit states.
  Kin kin;
  auto form = [&](const auto& value, Form& out) {
    unit(-1, q, qd, qdd);
    expand(sys, q, qd, qdd, kin);
    out.g0 = value(kin, 0.0);
    out.w_ag = value(kin, 1.0) - out.g0;
    for (int j = 0; j < N; ++j) {
      unit(j, q, qd, qdd);
      expand(sys, q, qd, qdd, kin);
      out.w[j] = value(kin, 0.0) - out.g0;
    }
  };
  f.nsw = static_cast<int>(switches_.size());
  for (int i = 0; i < f.nsw; ++i) {
    const Switch& sw = switches_[i];
    FastSwitch& fs = f.sw[i];
    const bool on = bit(mask, i);
    fs.clear = kPositionTol;
    double sign = 1.0;
    switch (sw.kind) {
      case SwitchKind::kGap: {
        const auto& g = m_.gaps[sw.index];
        sign = on ? 1.0 : -1.0;
        form([&](const Kin& k, double) { return gap_u(g, k.x) - g.gap_m; }, fs.a);
        if (g.compression_only) {
          form([&](const Kin& k, double) { return damper_force_length(g, gap_u(g, k.x) - g.gap_m, gap_ud(g, k.v)); },
               fs.b);
          fs.combine = FastSwitch::Combine::kMin;
        }
        fs.dip = true;  // on the stretch (the first form), for the damper too
        break;
      }
      case SwitchKind::kSoil: {
        const int dof = m_.ground_springs[sw.index].dof;
        sign = on ? -1.0 : 1.0;
        fs.dip = true;
        form([&](const Kin& k, double) { return k.x(dof); }, fs.a);
        break;
      }
      case SwitchKind::kStick: {
        const auto& p = m_.impacts[sw.index];
        if (on) {
          fs.clear = force_tol_;
          form([&](const Kin& k, double ag) { return contact_force_with(mask, k, ag, sw.index); }, fs.a);
        } else {
          fs.dip = true;
          form([&](const Kin& k, double) { return p.gap_m - (k.x(p.a) - k.x(p.b)); }, fs.a);
        }
        break;
      }
    }
    if (sign < 0.0) {  // -a, or -min(a, b) = max(-a, -b)
      for (Form* form_ : {&fs.a, &fs.b}) {
        for (double& w : form_->w) w = -w;
        form_->w_ag = -form_->w_ag, form_->g0 = -form_->g0;
      }
      if (fs.combine == FastSwitch::Combine::kMin) fs.combine = FastSwitch::Combine::kMax;
    }
  }
  f.status = Recurrence::Status::kReady;
  build_lanes(f);
}

void Engine::build_lanes(Recurrence& f) {
  const int r = f.r, N = 3 * r;
  LaneForm& L = f.lanes;
  L.ready = (r == 2 || r == 3) && f.decoupled && f.strain_diagonal && !f.has_dampers && f.nsw == 2;
  for (int i = 0; i < f.nsw; ++i)
    L.ready = L.ready && f.sw[i].dip && f.sw[i].combine == FastSwitch::Combine::kNone;
  if (!L.ready) return;
  for (int j = 0; j < r; ++j) {
    for (int b = 0; b < 3; ++b) {
      L.C[b][j] = f.c[b * r + j], L.B0[b][j] = f.b0[b * r + j], L.B1[b][j] = f.b1[b * r + j];
      for (int c = 0; c < 3; ++c) L.K[b][c][j] = f.At[c * r + j][b * r + j];
    }
    L.QL[j] = f.l[j], L.QX[j] = f.Q[j][j], L.QV[j] = f.Q[r + j][r + j];
    for (int nd = 0; nd < f.nodes; ++nd) {
      const auto& mv = f.node_v[nd];
      L.NM[nd][0][j] = mv[N][j], L.NM[nd][1][j] = mv[N + 1][j], L.NM[nd][2][j] = mv[N + 2][j];
      L.NM[nd][3][j] = mv[j][j], L.NM[nd][4][j] = mv[r + j][j];
      if (f.nodes == 3)
        for (int c = 0; c < 5; ++c) L.ND[j][c][nd] = L.NM[nd][c][j];
    }
    L.sw_w[j][0] = f.sw[0].a.w[j], L.sw_w[j][1] = f.sw[1].a.w[j];
    L.pw[j][0] = f.mr[j], L.pw[j][1] = f.dash[j];
  }
  if (f.nodes == 3)
    for (int nd = 0; nd < 3; ++nd) L.node_frac[nd] = f.node_frac[nd], L.node_weight[nd] = f.node_weight[nd];
}

long Engine::fast_steps(std::uint32_t mask, Kin& k, double& t, long n, long n_end, RunResult& out) {
  if (!fast_[mask]) {
    fast_[mask] = std::make_unique<Recurrence>();
    build_recurrence(mask, *fast_[mask], s_.dt_s, true);
  }
  const Recurrence& fine = *fast_[mask];
  if (fine.status != Recurrence::Status::kReady) return n;
  const int m = macro_.empty() ? 1 : macro_[mask];
  if (m == 1) return fast_shape(fine, 1, mask, k, t, n, n_end, out);
  // Sub-steps up to the next multiple of m, then m at a time while clear, then the rest.
  const long aligned = std::min(n_end, (n + m - 1) / m * m);
  if (n < aligned) {
    n = fast_shape(fine, 1, mask, k, t, n, aligned, out);
    if (n < aligned) return n;
  }
  if (!coarse_[mask]) {
    coarse_[mask] = std::make_unique<Recurrence>();
    build_recurrence(mask, *coarse_[mask], m * s_.dt_s, false);
  }
  if (coarse_[mask]->status == Recurrence::Status::kReady) {
    n = fast_shape(*coarse_[mask], m, mask, k, t, n, n_end, out);
    if (n + m <= n_end) return n;  // stopped at an event or a close call
  }
  return fast_shape(fine, 1, mask, k, t, n, n_end, out);
}

long Engine::fast_shape(const Recurrence& f, int m, std::uint32_t mask, Kin& k, double& t, long n, long n_end,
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
    return f.has_dampers ? fast_run_1dof<E, true, true, T>(f, m, mask, k, t, n, n_end, out)               \
                         : fast_run_1dof<E, true, false, T>(f, m, mask, k, t, n, n_end, out);             \
  return f.has_dampers ? fast_run_1dof<E, false, true, T>(f, m, mask, k, t, n, n_end, out)                \
                       : fast_run_1dof<E, false, false, T>(f, m, mask, k, t, n, n_end, out)
    if (track_) {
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
  // (The lanes keep the deck's extremes only: with track_extremes, fast_run.)
  const VectorIsa isa = f.lanes.ready && !track_ ? lane_isa(s_.vector_isa) : VectorIsa::kSse2;
  if (isa != VectorIsa::kSse2) {
    // Model 2 between impacts: the dofs side by side in AVX lanes, AVX-512's build where
    // the CPU has it.
#define BRIDGEPOUND_LANES(R, D)                                                                   \
  if (isa == VectorIsa::kAvx512)                                                                  \
    return exact ? fast_lanes_avx512<R, true, D>(f, m, mask, k, t, n, n_end, out)                 \
                 : fast_lanes_avx512<R, false, D>(f, m, mask, k, t, n, n_end, out);               \
  return exact ? fast_lanes_avx<R, true, D>(f, m, mask, k, t, n, n_end, out)                      \
               : fast_lanes_avx<R, false, D>(f, m, mask, k, t, n, n_end, out)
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
  return exact ? fast_run<R, S, true>(f, m, mask, k, t, n, n_end, out) \
               : fast_run<R, S, false>(f, m, mask, k, t, n, n_end, out)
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
long Engine::fast_run(const Recurrence& f, int m, std::uint32_t mask, Kin& k, double& t, long n, long n_end,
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
      // (w_0 q_0 + w_1 q_1) + w_2 q_2, then g0: fast_run_lanes' order.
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
    if (f.has_dampers)
      for (int i = 0; i < R; ++i) {
        double row = 0.0;
        for (int j = 0; j < R; ++j) row += f.D[i][j] * v[j];
        p.damp += row * v[i];
      }
    return p;
  };
  double e_in = energy_.input_J, e_dash = energy_.damping_J, e_damp = energy_.equivalent_damper_J;
  const double fixed = energy_.initial_J - energy_.impact_dissipated_J;
  double max_res = max_residual_, max_in = out.max_abs_input_J;
  DeckExtremes ext(out);
  auto note = [&](double x, double at) { ext.note(x, at); };
  // track_extremes: each reduced dof's q and q', each engaged gap's rate, over this run.
  const bool track = track_;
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
    if (track) track_step<R>(mask, f, y, y1, t1 - h, h, q_range, v_range, gap_range);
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
void Engine::track_step(std::uint32_t mask, const Recurrence& f, const double* y, const double* y1, double t, double h,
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
      Kin k0, k1;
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

/// fast_run for one reduced dof and two displacement switches (models 1 and 3, every
/// integrator): the same arithmetic, with (x, v), the two switches and
/// the (input, dashpot) powers as pairs in SSE2 registers (GCC/Clang vector extensions:
/// each lane's operations are the scalar ones, in the same order) and every coefficient
/// in a local, so the loop neither reloads the recurrence through `f` nor spills it.
/// Combine: a switch is a compression-only damper's min/max with a second form (model 3's
/// closed gap); Damp: an engaged damper's power enters the ledger; Exact: the exact
/// integrator (its step does not read a; the ledger at its Gauss nodes).
template <bool Exact, bool Combine, bool Damp, bool Track>
long Engine::fast_run_1dof(const Recurrence& f, int m, std::uint32_t mask, Kin& k, double& t, long n, long n_end,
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
  const double fixed = energy_.initial_J - energy_.impact_dissipated_J;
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

/// fast_run for a decoupled state of two or three reduced dofs with two displacement
/// switches and no damper (model 2 between impacts), for CPUs with AVX: the dofs advance
/// side by side in the lanes of a four-wide vector (f.lanes). Each lane's operations are
/// fast_run's for that dof, in the same order, the sums over the dofs in fast_run's order,
/// and no FMA: the results are fast_run's to the last bit, which is what runs without AVX
/// (there a four-wide operation would be two, and fast_run is faster).
template <int R, bool Exact, int Deck>
[[gnu::always_inline]] inline long Engine::fast_run_lanes(const Recurrence& f, int m, std::uint32_t mask, Kin& k,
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
  // as fast_run forms it, then g added.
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
  const double fixed = energy_.initial_J - energy_.impact_dissipated_J;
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
        // the dofs and then over the nodes in fast_run's order.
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
[[gnu::target("avx")]] long Engine::fast_lanes_avx(const Recurrence& f, int m, std::uint32_t mask, Kin& k, double& t,
                                                   long n, long n_end, RunResult& out) {
  return fast_run_lanes<R, Exact, Deck>(f, m, mask, k, t, n, n_end, out);
}
/// (AVX-512's 32 registers hold the loop's values without spilling; no FMA contraction in
/// this file, so its lanes still do the scalar operations.)
template <int R, bool Exact, int Deck>
[[gnu::target("avx512f,avx512vl")]] long Engine::fast_lanes_avx512(const Recurrence& f, int m, std::uint32_t mask,
                                                                   Kin& k, double& t, long n, long n_end,
                                                                   RunResult& out) {
  return fast_run_lanes<R, Exact, Deck>(f, m, mask, k, t, n, n_end, out);
}
#endif

RunResult Engine::run() {
  RunResult out;
  out.history.dof = n_;
  const double T = duration_;
  const double dt = s_.dt_s;
  const long nsteps = step_count(T, dt);
  out.duration_s = T;
  out.steps = nsteps;

  Kin k;
  k.x = Vec::Zero(n_), k.v = Vec::Zero(n_), k.a = Vec::Zero(n_);
  for (int i = 0; i < n_; ++i) k.x(i) = m_.initial_x_m[i], k.v(i) = m_.initial_v_m_s[i];
  std::uint32_t mask = 0;
  for (int i = 0; i < static_cast<int>(switches_.size()); ++i) {
    const Switch& sw = switches_[i];
    if (sw.kind == SwitchKind::kGap && gap_engage(m_.gaps[sw.index], k) > 0.0) mask |= 1u << i;
    if (sw.kind == SwitchKind::kSoil && k.x(m_.ground_springs[sw.index].dof) < 0.0) mask |= 1u << i;
    if (sw.kind == SwitchKind::kStick && switch_value(0, i, k, 0.0) < -kPositionTol)
      throw InputError({"", 0, "initial", "", std::string("the initial state closes the ") +
                                                  model::side_name(m_.impacts[sw.index].side) +
                                                  " gap beyond contact; expected separations >= 0"});
  }
  equilibrium(mask, k, 0.0);
  energy_.initial_J = kinetic(k.v) + strain(mask, k.x);
  track(k, 0.0, mask, out);
  const bool history = s_.record_history;
  if (history && !s_.history_sink) {
    const std::size_t rows = static_cast<std::size_t>(nsteps / s_.output_stride + 2);
    out.history.t_s.reserve(rows);
    out.history.x_m.reserve(rows * n_);
    out.history.v_m_s.reserve(rows * n_);
    out.history.deck_energy_J.reserve(rows);
    out.history.energy.reserve(rows);
  }
  if (history) record(k, 0.0, out);

  double t = 0.0;
  Kin trial, located, probe;
  const int nsw = static_cast<int>(switches_.size());
  const bool fast = s_.locate_events && s_.recurrence_kernel;
  for (long n = 0; n < nsteps; ++n) {
    // Whole steps clear of every event by the state's recurrence; the general step below
    // takes the step it stops at (an event, a close call, or the last step).
    if (fast && n + 1 < nsteps) {
      const long n0 = n;
      if (SharedStart* shared = n0 == 0 ? shared_start(mask) : nullptr) {
        // The first kernel run, as another analysis made it, or made here and kept.
        SharedStart::State st;
        start_key(mask, k, st);
        if (shared->find(st)) {
          resume(st, k, t, n, out);
        } else {
          n = fast_steps(mask, k, t, n, nsteps - 1, out);
          capture(k, t, n, out, st);
          shared->keep(st);
        }
      } else {
        n = fast_steps(mask, k, t, n, nsteps - 1, out);
      }
      out.kernel_steps += n - n0;
    }
    const double t_next = n + 1 == nsteps ? T : static_cast<double>(n + 1) * dt;
    if ((n & 255) == 0) core::check_stop();
    impacts_this_step_ = 0;
    int events = 0;
    bool nominal = n + 1 < nsteps;  // a whole step of length dt: cached factorization
    while (true) {
      const double h = nominal ? dt : t_next - t;
      step(mask, k, t, h, trial, nominal);
      int first = -1;
      double tau_first = h;
      for (int i = 0; i < nsw; ++i) {
        double end = h;  // the bracket's far end: the step end, or an interior dip
        const double at_end = switch_value(mask, i, trial, t + h);
        if (at_end >= -tolerance(mask, i)) {
          // Valid at both ends; a grazing crossing may still dip inside the step.
          if (!s_.locate_events || !interior_dip(mask, i, k, trial, h, end)) continue;
        }
        if (!s_.locate_events) {
          if (first < 0) first = i;
          continue;
        }
        const double offset = std::min(switch_value(mask, i, k, t), 0.0);
        auto f = [&](double tau) {
          step(mask, k, t, tau, probe, false);
          return switch_value(mask, i, probe, t + tau) - offset;
        };
        // At the step's end the trial step is that probe already (end < h: an interior dip).
        double f0 = switch_value(mask, i, k, t) - offset, fh = end == h ? at_end - offset : f(end);
        double lo = 0.0, hi = 0.0;
        // The step's cubic for this function, where it is one: first guesses, no steps.
        double g[4];
        const bool cubic = switch_cubic(mask, i, k, trial, h, g, true);
        auto gc = [&](double s) { return g[0] - offset + s * (g[1] + s * (g[2] + s * g[3])); };
        if (!(f0 > 0.0) && fh < 0.0 && cubic) {
          // Starting on the boundary: try the cubic's highest point inside the bracket first.
          double roots[2];
          const int nr = quadratic_roots(3.0 * g[3], 2.0 * g[2], g[1], h, roots);
          for (int r = 0; r < nr; ++r) {
            const double s = roots[r];
            if (!(s > 0.0 && s < end && gc(s) > 0.0)) continue;
            const double fs = f(s);
            if (fs > 0.0) {
              lo = s, f0 = fs;
              break;
            }
          }
        }
        if (!(f0 > 0.0) && fh < 0.0) {
          // Starting on the boundary (just after this element's own event): if the motion
          // first moves into the valid side, the crossing is a later one; look for a point
          // inside the bracket on the valid side.
          for (double sfrac = 0.5; sfrac > 1e-9; sfrac *= 0.5) {
            const double fs = f(sfrac * end);
            if (fs > 0.0) {
              lo = sfrac * end, f0 = fs;
              break;
            }
          }
        }
        if (f0 > 0.0 && fh < 0.0) {
          double guess = std::numeric_limits<double>::quiet_NaN(), slope = guess;
          if (cubic && gc(lo) > 0.0 && gc(end) < 0.0) {
            // The cubic's crossing by regula falsi and Newton on the cubic itself.
            double a = lo, b = end, s = lo + (end - lo) * (gc(lo) / (gc(lo) - gc(end)));
            for (int it = 0; it < 8; ++it) {
              const double v = gc(s);
              if (v > 0.0) a = s; else b = s;
              const double d = g[1] + s * (2.0 * g[2] + 3.0 * s * g[3]);
              double next = d != 0.0 ? s - v / d : 0.5 * (a + b);
              if (!(next > a && next < b)) next = 0.5 * (a + b);
              if (std::abs(next - s) <= 1e-15 * h) break;
              s = next;
            }
            guess = s, slope = g[1] + s * (2.0 * g[2] + 3.0 * s * g[3]);
          }
          hi = locate_crossing(f, lo, end, f0, fh, 4e-16 * h, guess, slope, 200, switch_noise(mask, i, k, trial));
          if (!(hi >= 0.0)) throw NumericalError("an event could not be located within its step", t);
        } else if (fh >= 0.0) {
          continue;  // violated only within rounding of the bracket: not an event
        }
        if (first < 0 || hi < tau_first) first = i, tau_first = hi;
      }
      if (first < 0) {
        accumulate(mask, k, trial, t, h);
        interior_peak(mask, k, trial, t, h, out);
        if (track_) note_interior(mask, k, trial, t, h);
        k = trial;
        t = t_next;
        track(k, t, mask, out);
        break;
      }
      if (!s_.locate_events) tau_first = h;
      if (tau_first > 0.0) {
        step(mask, k, t, tau_first, located, tau_first == dt);
        accumulate(mask, k, located, t, tau_first);
        interior_peak(mask, k, located, t, tau_first, out);
        if (track_) note_interior(mask, k, located, t, tau_first);
        k = located;
        t = tau_first == h ? t_next : t + tau_first;
        ++out.substeps;
        track(k, t, mask, out);
      }
      apply_switch(mask, first, k, t, out);
      equilibrium(mask, k, t);
      track(k, t, mask, out);
      nominal = false;
      if (++events > kMaxEventsPerStep)
        throw NumericalError("more than " + std::to_string(kMaxEventsPerStep) +
                                 " contact events in one step; the step cannot be completed",
                             t);
      if (t >= t_next) break;
    }
    if (history && ((n + 1) % s_.output_stride == 0 || n + 1 == nsteps)) record(k, t, out);
  }
  out.energy = energy_;
  out.energy.kinetic_J = kinetic(k.v);
  out.energy.strain_J = strain(mask, k.x);
  out.final_deck_energy_J = deck_energy(k);
  if (track_) {
    for (int i = 0; i < n_; ++i) {
      const bool deck = i == m_.deck;
      out.x_max_m.push_back(deck ? out.deck_max_x_m : x_range_[i].max);
      out.x_min_m.push_back(deck ? out.deck_min_x_m : x_range_[i].min);
      out.v_max_m_s.push_back(v_range_[i].max), out.v_min_m_s.push_back(v_range_[i].min);
    }
    out.gap_rate_max_m_s = gap_rate_;
  }
  const double scale = std::max(out.max_abs_input_J, energy_.initial_J);
  out.balance_error_rel = scale > 0.0 ? max_residual_ / scale : 0.0;
  return out;
}

bool Engine::switch_cubic(std::uint32_t mask, int i, const Kin& k0, const Kin& k1, double h, double g[4],
                          bool stretch) const {
  double c[kMaxDof] = {};  // (fixed length: zeroed by a few stores, not a call)
  const Switch& sw = switches_[i];
  const bool on = bit(mask, i);
  switch (sw.kind) {
    case SwitchKind::kGap: {
      const auto& g = m_.gaps[sw.index];
      if (g.compression_only && !stretch) return false;
      const double sign = on ? 1.0 : -1.0;
      if (g.a != kGround) c[g.a] += sign;
      if (g.b != kGround) c[g.b] -= sign;
      break;
    }
    case SwitchKind::kSoil:
      c[m_.ground_springs[sw.index].dof] = on ? -1.0 : 1.0;
      break;
    case SwitchKind::kStick: {
      if (on) return false;
      const auto& p = m_.impacts[sw.index];
      c[p.a] -= 1.0;
      c[p.b] += 1.0;
      break;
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

bool Engine::interior_dip(std::uint32_t mask, int i, const Kin& k0, const Kin& k1, double h, double& at) const {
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

void Engine::interior_peak(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h, RunResult& out) {
  if (s_.integrator == model::IntegratorKind::kExact) {
    exact_interior_extreme(mask, k0, k1, t, h, m_.deck, [&](double x, double at) { note_peak(x, at, out); });
    return;
  }
  cubic_peak(k0.x(m_.deck), k0.v(m_.deck), k0.a(m_.deck), k1.a(m_.deck), t, h, out);
}

template <class Note>
void Engine::exact_interior_extreme(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h, int dd,
                                    Note&& note) {
  {
    // The exact trajectory's extreme: where the dof's velocity changes sign in the step,
    // located on exact sub-steps from the guess of the velocity's quadratic (a linear in
    // the step), by Newton's steps with the exact acceleration as v's slope. Once a step
    // d = v / a is within 1e-6 h, the extreme is x - v d / 2 at s - d, in error by about
    // |jerk| d^3 / 6 and omega d^2: x* far below its rounding, its time within 1e-12 h.
    // Where Newton strays, a bracketing search to 1e-10 h (near the extreme x is flat,
    // x* - |a| (s - s*)^2 / 2, so that too puts x* below its rounding).
    const double v0 = k0.v(dd), v1 = k1.v(dd);
    if (!(v0 * v1 < 0.0)) return;
    const double sign = v0 > 0.0 ? 1.0 : -1.0;  // f = sign v falls through zero
    Kin p;
    double guess = std::numeric_limits<double>::quiet_NaN(), slope = guess;
    double roots[2];
    const double a0 = k0.a(dd), a1 = k1.a(dd);
    const int nr = quadratic_roots((a1 - a0) / (2.0 * h), a0, v0, h, roots);
    for (int i = 0; i < nr; ++i)
      if (roots[i] > 0.0 && roots[i] < h) guess = roots[i], slope = sign * (a0 + (a1 - a0) * roots[i] / h);
    double s = guess;  // (a NaN guess: no Newton step)
    for (int it = 0; it < 8 && s > 0.0 && s < h; ++it) {
      step(mask, k0, t, s, p, false);
      const double v = p.v(dd), d = v / p.a(dd);
      if (std::abs(d) <= 1e-6 * h) {
        if (!(s - d > 0.0 && s - d < h)) break;
        note(p.x(dd) - 0.5 * v * d, t + (s - d));
        return;
      }
      s -= d;
    }
    auto f = [&](double tau) {
      step(mask, k0, t, tau, p, false);
      return sign * p.v(dd);
    };
    double tau = locate_crossing(f, 0.0, h, sign * v0, sign * v1, 1e-10 * h, guess, slope, 100);
    if (!(tau >= 0.0)) tau = guess >= 0.0 ? guess : 0.5 * h;  // not closed: the best estimate
    step(mask, k0, t, tau, p, false);
    note(p.x(dd), t + tau);
  }
}

void Engine::note_state(std::uint32_t mask, const Kin& k) {
  for (int i = 0; i < n_; ++i) {
    if (i != m_.deck) x_range_[i].note(k.x(i));
    v_range_[i].note(k.v(i));
  }
  for (int i = 0; i < static_cast<int>(m_.gaps.size()); ++i)
    if (bit(mask, switch_bit(SwitchKind::kGap, i)))
      gap_rate_[i] = std::max(gap_rate_[i], std::abs(gap_ud(m_.gaps[i], k.v)));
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

void Engine::note_interior(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h) {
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
  for (int i = 0; i < static_cast<int>(m_.gaps.size()); ++i) {
    if (!bit(mask, switch_bit(SwitchKind::kGap, i))) continue;
    const auto& g = m_.gaps[i];
    Range r;  // u' on the step: its largest and smallest values
    const double u0 = gap_ud(g, k0.v), u1 = gap_ud(g, k1.v);
    r.note(u0), r.note(u1);
    r.note_hermite(u0, gap_ud(g, k0.a), u1, gap_ud(g, k1.a), h);
    gap_rate_[i] = std::max({gap_rate_[i], std::abs(r.max), std::abs(r.min)});
  }
}

void Engine::cubic_peak(double x0, double v0, double a0, double a1, double t, double h, RunResult& out) const {
  DeckExtremes e(out);
  e.note_cubic(x0, v0, a0, a1, t, h);
  e.to(out);
}

void Engine::accumulate(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h) {
  // Simpson's rule on the method's own interpolant: within a step the acceleration is
  // linear, so v(s) is quadratic and v(h/2) = v0 + h (3 a0 + a1) / 8. With a_g linear too,
  // the input power is a cubic and Simpson integrates it exactly; the dashpot powers
  // (quartics) to O(h^5). What is left in the balance is the integrator's own error.
  // The load is the one the integrator saw: a_g linear between the step's ends.
  const double ag0 = ag_(t), ag1 = ag_(t + h);
  if (s_.integrator == model::IntegratorKind::kExact) {
    // Three-point Gauss-Legendre on the exact trajectory (error O(h^7)), so the ledger of
    // the exact integrator is exact to about the precision of its events.
    StateSystem& sys = systems_[mask];
    const bool nominal = h == s_.dt_s;
    const int panels = exact_panels(h);
    const int nodes = 3 * panels;
    if (nominal) ensure_exact_nodes(sys, h);
    const Vec q = reduce(sys, k0.x), qd = reduce(sys, k0.v);
    Vec q1, qd1, qdd1;
    Kin p;
    for (int j = 0; j < nodes; ++j) {
      const double f = (j / 3 + kNode[j % 3]) / panels;  // fraction of the step
      if (nominal) exact_apply(sys, sys.exact_nodes[j], sys.fr, q, qd, ag0, ag1, h, f * h, q1, qd1, qdd1);
      else if ((omega_max_ + rate_max_) * f * h <= 1.0)
        exact_series(sys, sys.fr, q, qd, ag0, ag0 + (ag1 - ag0) * f, f * h, q1, qd1, qdd1);
      else exact_apply(sys, augmented_exp(sys, f * h), sys.fr, q, qd, ag0, ag1, h, f * h, q1, qd1, qdd1);
      expand(sys, q1, qd1, qdd1, p);
      const double w = kWeight[j % 3] * h / panels;
      const double ag = ag0 + (ag1 - ag0) * f;
      energy_.input_J += w * input_power(p.v, ag);
      energy_.damping_J += w * dashpot_power(p.v);
      energy_.equivalent_damper_J += w * damper_power(mask, p.v);
    }
    return;
  }
  Vec vm = k0.v + (h / 8.0) * (3.0 * k0.a + k1.a);
  energy_.input_J += h / 6.0 * (input_power(k0.v, ag0) + 4.0 * input_power(vm, 0.5 * (ag0 + ag1)) +
                                input_power(k1.v, ag1));
  energy_.damping_J += h / 6.0 * (dashpot_power(k0.v) + 4.0 * dashpot_power(vm) + dashpot_power(k1.v));
  energy_.equivalent_damper_J +=
      h / 6.0 * (damper_power(mask, k0.v) + 4.0 * damper_power(mask, vm) + damper_power(mask, k1.v));
}

}  // namespace

}  // namespace bridgepound::integrate

namespace bridgepound::integrate {

namespace {

/// Largest eigenvalue of a small symmetric matrix (of a diagonal one, as every state of
/// models 1 to 3 has, its largest diagonal entry without a solver).
double largest_eigenvalue(const Mat& a) {
  if (a.isDiagonal(0.0)) return a.diagonal().maxCoeff();
  const Eigen::MatrixXd m = a;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().maxCoeff();
}

}  // namespace

/// The fastest time scales over every contact state: the shortest period 2 pi / omega_max
/// and the shortest damping time 1 / lambda_max of Mr^-1/2 Cr Mr^-1/2.
std::pair<double, double> Engine::state_scales(const StateSystem& sys) {
  Mat k = sys.Kr, c = sys.Cr;
  for (int i = 0; i < sys.r; ++i)
    for (int j = 0; j < sys.r; ++j) {
      const double w = std::sqrt(sys.mr(i) * sys.mr(j));
      k(i, j) /= w;
      c(i, j) /= w;
    }
  const double omega2 = largest_eigenvalue(k), rate = largest_eigenvalue(c);
  const double inf = std::numeric_limits<double>::infinity();
  return {omega2 > 0.0 ? 2.0 * std::numbers::pi / std::sqrt(omega2) : inf, rate > 0.0 ? 1.0 / rate : inf};
}

std::pair<double, double> Engine::time_scales() const {
  const double inf = std::numeric_limits<double>::infinity();
  std::pair<double, double> out{inf, inf};
  for (const auto& sys : systems_) {
    const auto [period, damping_time] = state_scales(sys);
    out.first = std::min(out.first, period);
    out.second = std::min(out.second, damping_time);
  }
  return out;
}

void Engine::set_macro(int n) {
  macro_.assign(systems_.size(), 1);
  if (n <= 1) return;
  const double h = s_.dt_s;  // dt / n
  for (std::size_t mask = 0; mask < systems_.size(); ++mask) {
    const auto [period, damping_time] = state_scales(systems_[mask]);
    const double h_max = std::min(kMaxStepOverPeriod * period, kMaxStepOverDampingTime * damping_time);
    for (int d = 1; d <= n; ++d)
      if (n % d == 0 && d * h <= h_max * (1.0 + 1e-12)) macro_[mask] = d;
  }
}

namespace {

std::pair<double, double> time_scales(const model::Model& model) {
  motion::GroundMotion quiet;
  quiet.dt_s = 1.0;
  quiet.accel_m_s2 = {0.0, 0.0};
  SolverSettings s;
  s.dt_s = 1.0;
  return Engine(model, quiet, s).time_scales();
}

int substeps_for(const std::pair<double, double>& scales, double dt_s) {
  const auto [period, damping_time] = scales;
  const double h_max = std::min(kMaxStepOverPeriod * period, kMaxStepOverDampingTime * damping_time);
  if (!(dt_s > h_max)) return 1;
  const double n = std::ceil(dt_s / h_max * (1.0 - 1e-12));
  if (n > 1e6) throw NumericalError("the step would need more than a million sub-steps", 0.0);
  return static_cast<int>(n);
}

}  // namespace

int substeps_needed(const model::Model& model, double dt_s) { return substeps_for(time_scales(model), dt_s); }

void check_run(const motion::GroundMotion& motion, const SolverSettings& settings) {
  const double dt = settings.dt_s, T = motion.analysis_end_s();
  const std::string dt_text = fmt::format("{}", dt);
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError({"", 0, "analysis.dt", dt_text, "expected a time step > 0"});
  if (dt > T * (1.0 + 1e-12))
    throw InputError({"", 0, "analysis.dt", dt_text,
                      fmt::format("a step no longer than the analysis ({} s); for fewer output rows, "
                                  "analysis.output_stride (--output-stride)",
                                  T)});
  if (settings.integrator == model::IntegratorKind::kExact) {
    // Exact only where every step lies between two samples of the record.
    const double k = motion.dt_s / dt;
    if (std::abs(k - std::round(k)) > 1e-9 * k || std::round(k) < 1.0)
      throw InputError({"", 0, "analysis.dt", dt_text,
                        fmt::format("the exact integrator needs dt = the record's dt ({} s) divided by a whole number "
                                    "(it steps on the record's samples); for coarser output, analysis.output_stride",
                                    motion.dt_s)});
  }
  const double steps = std::ceil(T / dt - 1e-9);
  if (steps > limits::kSteps)
    throw InputError({"", 0, "analysis.dt", dt_text,
                      fmt::format("at most {:g} steps in one analysis; dt = {} s over {} s makes {:.3g}", limits::kSteps,
                                  dt, T, steps)});
  if (settings.record_history && steps / settings.output_stride > limits::kHistoryRows)
    throw InputError({"", 0, "analysis.output_stride", fmt::format("{}", settings.output_stride),
                      fmt::format("at most {:g} history rows; {:.3g} steps need an output stride of at least {:.0f}, "
                                  "or no history (--no-history)",
                                  limits::kHistoryRows, steps, std::ceil(steps / limits::kHistoryRows))});
}

RunResult simulate(const model::Model& model, const motion::GroundMotion& motion,
                   const SolverSettings& settings) {
  if (motion.points() < 2) throw NumericalError("the ground motion has fewer than two samples", 0.0);
  check_run(motion, settings);
  // Steps too long for the fastest contact state are split into equal sub-steps; the
  // history is still written at the requested dt.
  const bool exact = settings.integrator == model::IntegratorKind::kExact;
  // The exact integrator is exact at any step; the others are split where too coarse.
  Engine engine(model, motion, settings);
  const auto scales = engine.time_scales();
  const int n = settings.auto_substep && !exact ? substeps_for(scales, settings.dt_s) : 1;
  engine.set_step(settings.dt_s / n, settings.output_stride * n);
  engine.set_macro(n);
  RunResult r = engine.run();
  r.shortest_period_s = scales.first;
  r.shortest_damping_time_s = scales.second;
  r.substeps_per_step = n;
  r.steps = (r.steps + n - 1) / n;
  return r;
}

long step_count(double duration_s, double dt_s) {
  return std::max(1L, static_cast<long>(std::ceil(duration_s / dt_s - 1e-9)));
}

namespace {

bool same_key(const SharedStart::State& a, const SharedStart::State& b) {
  return a.dt_s == b.dt_s && a.macro == b.macro && a.integrator == b.integrator && a.series_rate == b.series_rate &&
         a.initial == b.initial;
}

}  // namespace

bool SharedStart::find(State& key) {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const State& s : kept_)
    if (same_key(s, key)) {
      key = s;
      ++reused_;
      return true;
    }
  return false;
}

void SharedStart::keep(const State& s) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (kept_.size() >= 16) return;
  for (const State& k : kept_)
    if (same_key(k, s)) return;
  kept_.push_back(s);
}

long SharedStart::reused() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return reused_;
}

std::vector<double> sample_record(const motion::GroundMotion& motion, double dt_s) {
  if (!(dt_s > 0.0)) throw NumericalError("the time step must be > 0", 0.0);
  const long nsteps = step_count(motion.analysis_end_s(), dt_s);
  std::vector<double> out(static_cast<std::size_t>(nsteps + 1));
  motion::Excitation(motion).sample(dt_s, 0, 1, nsteps + 1, out.data());
  return out;
}

double shortest_period(const model::Model& model) { return time_scales(model).first; }

}  // namespace bridgepound::integrate
