#pragma once
/// The bridge as the user described it (a bridge file after units are converted and every
/// rule of the interface is checked): plain values, SI units, nothing derived yet.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bridgepound/motion/ground_motion.hpp"

namespace bridgepound::model {

/// Which integrator steps the equations of motion.
enum class IntegratorKind {
  kWilsonTheta,  ///< the source study's: Wilson's theta method, total form
  kNewmark,      ///< Newmark's method, gamma and beta settable (average acceleration by default)
  kHht,          ///< Hilber-Hughes-Taylor alpha method
  kExact,        ///< state transition exp(A h), exact for a record linear between samples
};

/// "wilson-theta", "newmark", "hht", "exact".
const char* integrator_name(IntegratorKind kind);

/// How the model-3 damper acts while its gap is closed.
enum class DamperVariant {
  kPlain,            ///< linear dashpot in parallel with the abutment spring (the source study's)
  kCompressionOnly,  ///< total abutment force (spring + dashpot) clamped at >= 0
};

/// What a damping ratio of model 3's damper is a fraction of: 2 sqrt(k m_d), k being
/// (physics.md, Calibration) the abutment's spring, the pier's (the source study's "mass
/// and stiffness properties of the middle mass"), or both.
enum class DampingBasis {
  kDeckOnAbutment,         ///< k = k of that abutment (the default)
  kDeckOnPier,             ///< k = k_p
  kDeckOnPierAndAbutment,  ///< k = k_p + k of that abutment
};
/// "deck-on-abutment", "deck-on-pier", "deck-on-pier-and-abutment".
const char* damping_basis_name(DampingBasis basis);

/// The backfill behind an abutment's gap (abutments.backfill).
enum class BackfillLaw {
  kLinear,         ///< a linear spring (the source study's)
  kElastoplastic,  ///< linear up to passive_capacity, then yielding; the gap grows by the set
  kCaltransSdc20,  ///< the same, K and P from the backwall by Caltrans SDC 2.0 (2019) §6.3.1.2
  kCaltransSdc17,  ///< ... by the SDC 1.7 form (K_i = 50 kip/in/ft, 5.0 ksf)
  kHyperbolic,     ///< OpenSees' HyperbolicGapMaterial (Duncan-Mokwa), as a piecewise-linear fit
};
/// "linear", "elastoplastic", "caltrans-sdc-2.0", "caltrans-sdc-1.7", "hyperbolic".
const char* backfill_law_name(BackfillLaw law);
/// The Caltrans laws, which derive the stiffness and capacity from the backwall.
inline bool is_caltrans(BackfillLaw law) {
  return law == BackfillLaw::kCaltransSdc20 || law == BackfillLaw::kCaltransSdc17;
}

/// Elastomeric bearings between a deck (a frame) and its seat: their shear stiffness
/// k = n G A / h_rt (given, or from the pads), sliding at mu N where a friction is given
/// (elastic-perfectly plastic then: F_y = mu N; N the dead load on them, held constant).
struct BearingSpec {
  double stiffness_N_per_m = 0.0;
  std::optional<double> slip_force_N;  ///< mu N; none: they do not slide
};

/// One abutment: the gap in front of it and its backfill.
struct AbutmentSpec {
  double gap_m = 0.0;
  double stiffness_N_per_m = 0.0;          ///< soil spring in compression (all models)
  double tension_stiffness_N_per_m = 0.0;  ///< model 2; equals stiffness unless given
  std::optional<double> mass_kg;           ///< model 2
  double damping_N_s_per_m = 0.0;          ///< soil dashpot, model 2
  std::optional<double> restitution;       ///< model 2, 0 <= e <= 1
  std::optional<double> impact_stiffness_N_per_m;      ///< model 2 contact laws linear, kelvin-voigt
  std::optional<double> hertz_stiffness_N_per_m1_5;    ///< model 2 contact laws hertz, hertzdamp, jankowski
  /// Model 3: given in N s/m, or as a ratio (deck-on-abutment basis); model 3 needs one of
  /// them (0 written for none).
  std::optional<double> equivalent_damping_N_s_per_m;
  std::optional<double> equivalent_damping_ratio;
  double initial_velocity_m_s = 0.0;       ///< model 2
  double initial_displacement_m = 0.0;     ///< model 2
  /// The backfill's law and passive capacity (N; given, or from the backwall for the
  /// Caltrans laws, which derive stiffness_N_per_m too); the backwall's width, height and
  /// skew (degrees) as given.
  BackfillLaw backfill = BackfillLaw::kLinear;
  /// A yielding backfill's set where it is pulled back (abutments.backfill_set): kept (false,
  /// the default: the gap stays grown, OpenSees' ElasticPPGap with `damage`) or recovered
  /// (true: the fill follows back towards the original gap, ElasticPPGap without it).
  bool backfill_recovers = false;
  /// The hyperbolic backfill's failure ratio R_f and its unloading stiffness K_ur (none:
  /// the stiffness, K_max): F = d / (1/K_max + R_f d / F_ult), F_ult = passive_capacity.
  std::optional<double> failure_ratio;
  std::optional<double> unload_stiffness_N_per_m;
  std::optional<double> passive_capacity_N;
  std::optional<double> backwall_width_m, backwall_height_m;
  std::optional<double> skew_deg;
  /// The seat's width, m (the unseating check): given, or the AASHTO / Caltrans minimum
  /// N = (305 + 2.5 L + 10 H)(1 + 0.000125 S^2) mm (seat_width = "aashto-minimum"; L
  /// deck.length, H pier.height in m, S the skew in degrees); none: no check.
  std::optional<double> seat_width_m;
  bool seat_width_minimum = false;
  /// The deck's (the end frame's) bearings on this abutment's seat: a spring to the ground
  /// in every model (the seat stands on the abutment's foundation; the abutment mass of
  /// model 2 is its backwall and fill).
  std::optional<BearingSpec> bearing;
};

/// The integrators' parameters unless set (AnalysisSpec's and integrate::SolverSettings').
inline constexpr double kDefaultTheta = 1.4;   ///< Wilson (the source study's)
inline constexpr double kDefaultGamma = 0.5;   ///< Newmark: the average acceleration rule
inline constexpr double kDefaultBeta = 0.25;
inline constexpr double kDefaultAlpha = -0.05; ///< HHT

/// Solver settings, apart from the model so a sweep can vary them.
struct AnalysisSpec {
  IntegratorKind integrator = IntegratorKind::kExact;  ///< converged at any dt; the source study used kWilsonTheta
  double theta = kDefaultTheta;
  double gamma = kDefaultGamma;  ///< Newmark
  double beta = kDefaultBeta;    ///< Newmark
  double alpha = kDefaultAlpha;  ///< HHT, -1/3 <= alpha <= 0
  double dt_s = 0.0;        ///< 0: the record's dt
  int output_stride = 1;    ///< write every n-th step to history.csv
};

/// Where a key's value was written: a file and line, or the command-line option.
struct Origin {
  std::string file;
  long line = 0;
};

/// The pier's force-deformation law (pier.law).
enum class PierLaw {
  kElastic,        ///< k_p x: the source study's
  kElastoplastic,  ///< elastic-perfectly plastic: k_p x up to +-F_y
  kBilinear,       ///< bilinear with kinematic hardening: post-yield stiffness b k_p
};
/// "elastic", "elastoplastic", "bilinear".
const char* pier_law_name(PierLaw law);

/// A pier: the one of [pier], or a frame's bent (the longitudinal stiffness of its columns).
struct PierSpec {
  double stiffness_N_per_m = 0.0;
  std::optional<double> damping_N_s_per_m;
  std::optional<double> damping_ratio;  ///< of 2 sqrt(k m), m the deck's (the frame's) mass
  PierLaw law = PierLaw::kElastic;
  std::optional<double> yield_force_N;  ///< the yielding laws only
  double post_yield_ratio = 0.0;        ///< bilinear: b, the post-yield stiffness b k
  std::optional<double> height_m;
  /// c in N s/m: given directly, or 2 zeta sqrt(k m), or 0.
  double damping(double mass_kg) const;
};

/// One frame of a bridge of several ([[frames]]): a deck mass on its bent.
struct FrameSpec {
  std::string name;       ///< as given, or "frame_1", "frame_2", ...
  double mass_kg = 0.0;
  std::optional<double> length_m;  ///< what an AASHTO minimum seat width reads
  PierSpec pier;
};

/// A restrainer cable across a hinge (its units together): tension only, taut once the
/// hinge opens past its slack, yielding at yield_force with its slack growing by the
/// elongation (OpenSees' ElasticPPGap in tension with `damage`).
struct RestrainerSpec {
  double stiffness_N_per_m = 0.0;  ///< n E A / L
  double slack_m = 0.0;
  std::optional<double> yield_force_N;  ///< none: elastic
};

/// An in-span hinge between frames i and i + 1 ([[hinges]], in order): the gap that closes
/// when frame i moves toward frame i + 1, treated as the bridge's --model treats every gap
/// (or as its own `model`): a gap spring (model 1), Newton's impact between the frames
/// (model 2), the spring with an equivalent damper (model 3).
struct HingeSpec {
  std::string name;  ///< as given, or "hinge_1", ...
  double gap_m = 0.0;
  double stiffness_N_per_m = 0.0;  ///< models 1 and 3 (a pounding stiffness)
  std::optional<double> restitution;  ///< model 2
  std::optional<double> equivalent_damping_N_s_per_m;  ///< model 3
  std::optional<double> equivalent_damping_ratio;      ///< of 2 sqrt(k m1 m2 / (m1 + m2))
  std::optional<int> model;  ///< 1, 2, 3: this hinge's treatment whatever --model says
  std::optional<RestrainerSpec> restrainer;
  std::optional<double> seat_width_m;  ///< the unseating check on the hinge's opening
  /// seat_width = "aashto-minimum": N = (305 + 2.5 L + 10 H)(1 + 0.000125 S^2) mm with, for a
  /// hinge within a span (AASHTO LRFD 4.7.4.4, as recalled), L the sum of the deck's lengths to
  /// either side (the two frames' lengths), H the mean height of the two frames' piers and S
  /// the hinge's skew.
  bool seat_width_minimum = false;
  std::optional<double> skew_deg;
  std::optional<BearingSpec> bearing;  ///< a frame's bearings on the other's seat (elastic, or sliding at mu N)
};

/// Everything a bridge file says. `file` is kept so later errors can name it.
struct BridgeSpec {
  std::string file;
  std::string title;
  double deck_mass_kg = 0.0;
  /// The deck's length to the next expansion joint and the pier's height, m: what the
  /// AASHTO minimum seat width reads (AbutmentSpec::seat_width_minimum).
  std::optional<double> deck_length_m, pier_height_m;
  double pier_stiffness_N_per_m = 0.0;
  std::optional<double> pier_damping_N_s_per_m;
  std::optional<double> pier_damping_ratio;
  /// A yielding pier (a column's lateral force-deformation): its law, F_y, N (set for the
  /// yielding laws only) and, bilinear, the post-yield stiffness as a fraction b of k_p.
  PierLaw pier_law = PierLaw::kElastic;
  std::optional<double> pier_yield_force_N;
  double pier_post_yield_ratio = 0.0;
  AbutmentSpec left;
  AbutmentSpec right;
  DamperVariant damper = DamperVariant::kPlain;
  /// What abutments.equivalent_damping_ratio is a fraction of.
  DampingBasis damping_basis = DampingBasis::kDeckOnAbutment;

  /// A bridge of several frames ([[frames]], at least two; a single [[frames]] entry is read
  /// as [deck] and [pier]) and the hinges between them (one fewer). deck_mass_kg and the
  /// pier_* values are then unused (0).
  std::vector<FrameSpec> frames;
  std::vector<HingeSpec> hinges;

  motion::MotionRequest motion;   ///< source resolved against the bridge file's folder
  double motion_scale = 1.0;
  double motion_duration_s = 0.0;  ///< 0: the whole record
  double motion_pad_s = 0.0;       ///< seconds of zero acceleration appended to the record

  double initial_deck_displacement_m = 0.0;
  double initial_deck_velocity_m_s = 0.0;

  AnalysisSpec analysis;

  /// Where the motion keys came from, so errors found later (reading the record) can name
  /// the file and line or the option.
  std::map<std::string, Origin> origins;

  /// Values given that cannot take effect (an integrator's parameter where another
  /// integrator runs), each a sentence naming its file and line or option. The command line
  /// prints them and summary.json lists them.
  std::vector<std::string> warnings;

  /// c_p in N s/m: given directly, or 2 zeta sqrt(k_p m_d), or 0.
  double pier_damping() const;
  /// The pier's yield displacement F_y / k_p, m (0 for a linear pier).
  double pier_yield_displacement() const;
  /// [pier] as a PierSpec, and back.
  PierSpec pier() const;
  void set_pier(const PierSpec& p);
};

}  // namespace bridgepound::model
