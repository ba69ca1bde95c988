#pragma once
/// The immutable description of what is simulated: a line of lumped masses joined to the
/// ground and to each other by springs, dashpots, gap springs and impact pairs.
/// The source study's three models are presets built from a BridgeSpec (build_model);
/// a multi-span bridge is another preset over the same elements.
///
/// Conventions (docs/theory.md): x_i is the displacement of mass i relative to the ground,
/// positive toward the right abutment; every mass is loaded by -m_i a_g(t).

#include <string>
#include <vector>

#include "bridgepound/model/bridge_spec.hpp"

namespace bridgepound::model {

/// The degrees of freedom an engine built for this project handles at most.
inline constexpr int kMaxDof = 8;
/// The frames a bridge may have ([[frames]]): model 2 adds the two abutment masses.
inline constexpr int kMaxFrames = kMaxDof - 2;
/// Index standing for the ground in an element's end.
inline constexpr int kGround = -1;

enum class ModelKind { kGapSpring = 1, kClassicalImpact = 2, kEquivalentDamper = 3 };
enum class Side { kLeft, kRight };

/// "gap-spring", "classical-impact", "equivalent-damper".
const char* model_name(ModelKind kind);
const char* side_name(Side side);
/// Accepts 1, 2, 3 or the names; throws InputError (key "--model") otherwise.
ModelKind parse_model_kind(const std::string& text);

struct Mass {
  std::string name;  ///< "deck", "abutment_left", ...
  double mass_kg = 0.0;
};

/// Spring from a mass to the ground, bilinear about x = 0:
/// force k_pos x for x > 0 and k_neg x for x < 0.
struct GroundSpring {
  int dof = 0;
  double stiffness_pos_N_per_m = 0.0;
  double stiffness_neg_N_per_m = 0.0;
  bool is_bilinear() const { return stiffness_pos_N_per_m != stiffness_neg_N_per_m; }
};

/// Linear dashpot from a mass to the ground.
struct GroundDashpot {
  int dof = 0;
  double damping_N_s_per_m = 0.0;
};

/// Spring behind a gap between ends a and b (kGround allowed): with u = x_a - x_b, the
/// element is closed while u > gap and then pushes b forward and a back with
/// k (u - gap) + c u'. compression_only clamps that force at >= 0.
///
/// With a capacity P > 0 (a backfill's passive capacity, OpenSees' ElasticPPGap with
/// `damage`): the spring's force k (u - gap - s) never exceeds P; while it is at P the set s
/// grows with u (the fill pushed back), and it stays: the gap is gap + s from then on.
/// Yield, unloading (where u' turns), closing and opening are events; P |ds| is plastic_J.
struct GapSpring {
  int a = kGround;
  int b = kGround;
  double gap_m = 0.0;
  double stiffness_N_per_m = 0.0;
  double damping_N_s_per_m = 0.0;
  bool compression_only = false;
  Side side = Side::kRight;
  double capacity_N = 0.0;  ///< 0: none (linear behind its gap)
  int label = -1;           ///< its name in Model::labels (events.csv's element), or -1
  /// A restrainer cable (a = the far frame, b = the near one: taut while the hinge opens past
  /// its slack, yielding at its capacity with its slack growing): its events are taut and
  /// slack, not close and open.
  bool cable = false;
  /// With a capacity: the fill recovers its set where it is pulled back (OpenSees'
  /// ElasticPPGap without `damage`): with its force at 0 and a set s > 0, the zero-force point
  /// follows u back towards the original gap until u' turns or s is 0.
  bool recovers = false;
  /// A hyperbolic backfill (OpenSees' HyperbolicGapMaterial; capacity_N its F_ult) as a
  /// piecewise-linear fit of its envelope: breakpoints of the closure d = u - gap and the
  /// force, from (0, 0), the last segment continuing at its slope (HyperbolicFit). Off the
  /// envelope it unloads and reloads along unload_stiffness, no tension, its set kept; back
  /// on the envelope where it left it. Empty: not hyperbolic.
  std::vector<double> envelope_m{}, envelope_N{};
  double unload_stiffness_N_per_m = 0.0;
  double failure_ratio = 0.0;  ///< R_f of the hyperbola fitted (the export's)
  bool hyperbolic() const { return !envelope_m.empty(); }
};

/// Two masses that collide by Newton's law: separation d = gap - (x_a - x_b) >= 0; at
/// d = 0 with closing speed w = x_a' - x_b' > 0 the relative velocity is reversed and
/// scaled by e, momentum conserved.
struct ImpactPair {
  int a = 0;
  int b = 0;
  double gap_m = 0.0;
  double restitution = 0.0;
  Side side = Side::kRight;
  int label = -1;  ///< its name in Model::labels, or -1
};

/// A spring and a dashpot between two masses (or a mass and the ground, kGround): with
/// u = x_a - x_b, the force k u + c u' pushes b forward and a back (a bearing; a column
/// between two frames). Its dashpot's energy is damping.
struct SpringDashpot {
  int a = 0;
  int b = kGround;
  double stiffness_N_per_m = 0.0;
  double damping_N_s_per_m = 0.0;
};

/// A tension-only cable (a hinge restrainer) from a to b with slack: with u = x_b - x_a,
/// taut while u > slack, pulling them together with k (u - slack) + c u'; slack exerts
/// nothing. Its dashpot's energy is damping.
struct Cable {
  int a = 0;
  int b = 0;
  double slack_m = 0.0;
  double stiffness_N_per_m = 0.0;
  double damping_N_s_per_m = 0.0;
  Side side = Side::kRight;  ///< the side its events report
  int label = -1;            ///< its name in Model::labels, or -1
};

/// An elastic-perfectly-plastic spring from a mass to the ground (or to another mass,
/// `other`: x is then x_dof - x_other): force k (x - x_p) while
/// |k (x - x_p)| < F_y; F_y (with the sign of the loading) while it yields, the plastic
/// offset x_p moving with x; it unloads elastically where the velocity turns. Yield and
/// unloading are events; the plastic work F_y |dx_p| is Energy::plastic_J.
struct ElastoPlasticSpring {
  int dof = 0;
  double stiffness_N_per_m = 0.0;
  double yield_force_N = 0.0;
  double initial_offset_m = 0.0;  ///< x_p at t = 0
  Side side = Side::kRight;       ///< the side its events report
  int label = -1;                 ///< its name in Model::labels, or -1
  /// Its other end: the ground, or a mass (a hinge's sliding bearings between two frames),
  /// x then the relative displacement x_dof - x_other.
  int other = kGround;
};

/// Two dofs whose relative displacement x_a - x_b the run's extremes track (a hinge's
/// closure and opening; SolverSettings::track_extremes): RunResult::pair_max_m, pair_min_m.
struct TrackedPair {
  int a = 0, b = 0;
};

struct Model {
  ModelKind kind = ModelKind::kGapSpring;
  std::vector<Mass> masses;
  std::vector<GroundSpring> ground_springs;
  std::vector<GroundDashpot> ground_dashpots;
  std::vector<GapSpring> gaps;
  std::vector<ImpactPair> impacts;
  std::vector<SpringDashpot> springs;
  std::vector<Cable> cables;
  std::vector<ElastoPlasticSpring> plastic_springs;
  int deck = 0;  ///< the deck's dof (deck energy and outputs; a bridge of frames: the first frame)
  /// A bridge of several frames (build_model from BridgeSpec::frames): each frame's dof, in
  /// order; its impacts' deck loss is the frames' (every frame's kinetic energy lost), and
  /// its events report the velocities of each element's two ends (a, b). Empty: the source
  /// study's bridge, one deck.
  std::vector<int> frames;
  /// The names of the elements that carry a label (events.csv's element column,
  /// RunResult::engagements); empty where none does (the source study's bridge).
  std::vector<std::string> labels;
  std::vector<TrackedPair> tracked_pairs;
  std::vector<double> initial_x_m;
  std::vector<double> initial_v_m_s;
  DamperVariant damper = DamperVariant::kPlain;  ///< what model 3's gaps use, for reports

  int dof() const { return static_cast<int>(masses.size()); }
};

/// The hyperbolic envelope F(d) = d / (1/K_max + R_f d / F_ult) (d >= 0 the closure beyond
/// the gap) as N segments interpolating it at breakpoints spaced so that each chord's error
/// is about the same (equal steps of 1/sqrt(1/K) - 1/sqrt(1/K + R_f d / F_ult)), up to
/// where F reaches 95 % of its asymptote F_ult / R_f, then a last segment at the
/// hyperbola's slope there. max_error_N: the fit's largest distance from the hyperbola up
/// to that end (sampled finely).
struct HyperbolicFit {
  std::vector<double> d_m, force_N;
  double end_m = 0.0;
  double max_error_N = 0.0;
};
inline constexpr int kHyperbolicSegments = 14;  ///< with the last one: a fill's 16 states
HyperbolicFit hyperbolic_fit(double k_max_N_per_m, double failure_ratio, double f_ult_N);
/// The fit's envelope at closure d >= 0 (GapSpring::envelope_*), and its area from 0 to d.
double envelope_force(const GapSpring& g, double d_m);
double envelope_work(const GapSpring& g, double d_m);

/// Whether the model has an element that yields (a plastic spring, a gap with a capacity):
/// its plastic work is reported.
bool yields(const Model& m);

/// Builds one of the source study's models from a bridge. Checks what that model needs
/// (abutment masses and restitution for model 2; the damper for model 3) and throws
/// InputError naming the bridge file and key when something is missing.
Model build_model(const BridgeSpec& bridge, ModelKind kind);

/// One element of the bridge as a model of one dof (mass 1 kg, at rest) whose displacement
/// is the element's deformation u, for integrate::drive (`bridgepound hysteresis`): "pier"
/// (the one deck's) or a frame's name (its pier, any law), "abutment_left" and
/// "abutment_right" (the backfill behind its gap, as model 1 has it: u its closure), a
/// hinge's name (its pounding spring behind its gap), NAME_restrainer (u the hinge's
/// opening), NAME_bearing (u the hinge's closure), "bearing_left", "bearing_right". InputError (key --element) for another name,
/// with the names this bridge has (element_names).
Model element_model(const BridgeSpec& bridge, const std::string& name);
std::vector<std::string> element_names(const BridgeSpec& bridge);

/// InputError (key "frames") where the bridge has several frames: `what` (a command, an
/// option) analyses only the source study's bridge so far; `run` analyses any.
void refuse_frames(const BridgeSpec& bridge, const std::string& what);

/// The InputError (key "initial") of an initial state in which the pair on `side` overlaps,
/// its separation < 0: what build_model, the engine and the contact-law engine all say.
[[noreturn]] void throw_initial_overlap(const std::string& file, Side side, double separation_m);

/// Model 3's damper coefficient for one side (bridge.left or bridge.right): equivalent_damping,
/// or ratio * 2 sqrt(k_abutment m_deck) (a bridge of frames: m of the frame on that abutment).
double equivalent_damping(const BridgeSpec& bridge, const AbutmentSpec& side);

}  // namespace bridgepound::model
