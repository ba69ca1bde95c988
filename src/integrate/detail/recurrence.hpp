#pragma once
/// One contact state's step as a linear recurrence (docs/theory.md §5b), with the forms a
/// kernel step needs: the switching functions, the energy powers, the stored energy.

#include <cstdint>

#include "lanes.hpp"

namespace bridgepound::integrate::detail {

/// Reduced dofs the fixed-size recurrence kernel handles; a larger contact state (a
/// multi-span bridge) takes the general step, which gives the same result more slowly.
inline constexpr int kFastMaxR = 3;
inline constexpr int kFastMaxN = 3 * kFastMaxR;
inline constexpr int kFastMaxSwitches = 8;
inline constexpr int kFastMaxNodes = 12;    ///< Gauss nodes of an exact step's energy sums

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
  /// a is a velocity (weights on q' only: a yielding spring still loading), quadratic on a
  /// step, so it stays above its chord less h |w . (q''(h) - q''(0))| / 8; only
  /// kernel_general's Rate instances take a state with one.
  bool rate = false;
  double clear = 0.0;      ///< the step is the kernel's only while the value stays above this
};

/// A decoupled state's recurrence by lanes, for the lane kernel: lane j is reduced dof j;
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
  double dash[kFastMaxR] = {};  ///< dashpots to the ground, reduced (diagonal)
  /// Dashpots between two reduced dofs (a bearing's, a column's between frames), into
  /// damping_J as q'^T Dd q', Dd = sum c w w^T.
  bool has_coupled_dashpots = false;
  double Dd[kFastMaxR][kFastMaxR] = {};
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
  bool has_rates = false;  ///< a switch is a rate's (FastSwitch::rate)
  /// The engaged gaps (their model.gaps index) and the weights of their rate u' on q'.
  int ngap = 0;
  int gap_index[kFastMaxSwitches] = {};
  double gap_w[kFastMaxSwitches][kFastMaxR] = {};
  /// Exact integrator: q' at each Gauss node as a map of (y0, a_g0, a_g1, 1).
  int nodes = 0;
  double node_frac[kFastMaxNodes] = {}, node_weight[kFastMaxNodes] = {};
  double node_v[kFastMaxNodes][kFastMaxN + 3][kFastMaxR];  ///< [node][column][velocity], where nodes > 0
  LaneForm lanes;  ///< the same by lanes, where the lane kernel takes the state
  /// The step it was built for, so that its loads can be formed anew.
  double h = 0.0;
  bool nominal = true;
  /// The state's loads move with the run's offsets (a plastic offset): c, the stored
  /// energy's l and e0, the switching functions' g0 and the exact nodes' constants are
  /// formed anew (Engine::refresh_recurrence_loads) when the offsets have moved since
  /// offsets_version; A, b0, b1 and every weight stay.
  bool loads_move = false;
  long offsets_version = 0;
  /// Constant forces (a yielding spring's): their work, plastic_J, is pf . (q - q_start),
  /// which the kernel books as a potential (pf is in l too) and writes back on leaving.
  bool has_forces = false;
  double pf[kFastMaxR] = {};
};

}  // namespace bridgepound::integrate::detail
