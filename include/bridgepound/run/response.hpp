#pragma once
/// What an engineer reads first in an analysis (beyond the deck's peak): the bridge's
/// periods in each contact state, and the peak forces and abutment displacements, each
/// from the run's extremes (SolverSettings::track_extremes) and events.

#include <optional>
#include <string>
#include <vector>

#include "bridgepound/run/run.hpp"

namespace bridgepound::run {

/// Natural periods, s, of the linear systems the model moves in (undamped, each one state;
/// 0 where a stiffness is 0).
struct Periods {
  double deck_on_pier_s = 0.0;                     ///< 2 pi sqrt(m_d / k_p)
  double deck_on_pier_and_right_abutment_s = 0.0;  ///< the right gap closed: k_p + k_R
  double deck_on_pier_and_left_abutment_s = 0.0;   ///< the left gap closed: k_p + k_L
  /// Model 2: each abutment mass on its soil spring, pushed into the fill (k) and pulled
  /// away from it (tension_stiffness); the deck and an abutment moving together.
  std::optional<double> right_abutment_on_soil_s, right_abutment_on_soil_tension_s;
  std::optional<double> left_abutment_on_soil_s, left_abutment_on_soil_tension_s;
  std::optional<double> deck_with_right_abutment_s, deck_with_left_abutment_s;
};
Periods periods(const model::BridgeSpec& bridge, model::ModelKind kind);

/// The unseating check at an abutment's seat (AbutmentSpec::seat_width_m): the deck's
/// largest displacement away from that abutment, the seat moving with the ground (exact:
/// the deck's extremes), against the seat's width.
struct SeatCheck {
  double width_m = 0.0;
  bool minimum = false;         ///< the AASHTO minimum, not a given width
  double displacement_m = 0.0;  ///< the deck's largest displacement away from the abutment
  double margin_m = 0.0;        ///< width - displacement
  bool unseated = false;        ///< margin < 0
};

/// The bearings on an abutment's seat (AbutmentSpec::bearing): their largest force, N
/// (k times the deck's largest |x| until they slide, then mu N: exact), whether they slid,
/// how far they stand displaced at the end (their slip offset, m) and their plastic
/// (friction) work, J.
struct BearingResponse {
  double stiffness_N_per_m = 0.0;
  std::optional<double> slip_force_N;
  double force_N = 0.0;
  bool slid = false;
  double slip_m = 0.0;
  double plastic_work_J = 0.0;
};

/// One abutment's peak forces, N (magnitudes), and displacements, m.
struct AbutmentResponse {
  double spring_N = 0.0;           ///< the abutment (soil) spring pushed into the fill
  double spring_tension_N = 0.0;   ///< model 2: its soil spring pulled away from the fill
  double damper_N = 0.0;           ///< model 3: c_eq |u'| while the gap is closed
  /// Model 2: the abutment mass's largest displacement into the fill and away from it.
  std::optional<double> displacement_into_fill_m, displacement_away_m;
  /// The gap's largest closure beyond contact (models 1, 3: deck displacement past the gap).
  double penetration_m = 0.0;
  /// A yielding backfill (AbutmentSpec::backfill): its set at the end (by which its gap,
  /// model 2's the abutment mass's, has grown), m. spring_N is then at most its capacity.
  std::optional<double> backfill_set_m;
  std::optional<double> backfill_plastic_work_J;  ///< P s
  std::optional<SeatCheck> seat;
  std::optional<BearingResponse> bearing;
};

/// A yielding pier's (BridgeSpec::pier_yield_force_N) deformation, m being its peak
/// |x_d|: ductility m / u_y (u_y = F_y / k_p); the displacement at which its force is 0 at
/// the end, (1 - b) x_p (where the deck comes to rest once it stops moving, no abutment
/// touching); the plastic work is the run's Energy::plastic_J.
struct PierYield {
  double yield_displacement_m = 0.0;
  double ductility = 0.0;
  double residual_displacement_m = 0.0;
  bool yielded = false;  ///< the peak passed u_y
  /// Its plastic work, J: the run's plastic_J less the yielding fills' (P s each, exact:
  /// a fill's set grows only at P and never shrinks).
  double plastic_work_J = 0.0;
};

struct Response {
  Periods periods;
  /// The pier's force at its peak deformation m on its backbone: k_p m, or yielding
  /// F_y + b k_p (m - u_y). Exact for a linear or elastic-perfectly-plastic pier; with
  /// hardening the largest force the pier can have reached (kinematic hardening keeps the
  /// force within the backbone's two lines).
  double pier_spring_N = 0.0;
  std::optional<PierYield> pier_yield;
  double pier_damper_N = 0.0;   ///< c_p max |x_d'|
  AbutmentResponse left, right;
  /// Model 2: the largest impulse on the deck of one impact (m_d |dv_d|, N s), and the
  /// largest closing speed, m/s, of an impact.
  std::optional<double> max_impact_impulse_N_s, max_closing_speed_m_s;
};

/// From an analysis run with track_extremes (run::analyze does); throws std::logic_error
/// for one without.
Response response(const Analysis& a);

/// The bearings on `side`'s seat, the deck (or end frame) on them at most `peak_abs_x_m`
/// from the seat; none where the side has none.
std::optional<BearingResponse> bearing_response(const Analysis& a, model::Side side, double peak_abs_x_m);
/// The same for the bearings `spec` whose sliding element is labelled `name` (a hinge's:
/// NAME_bearing), u their deformation.
BearingResponse bearing_response(const Analysis& a, const model::BearingSpec& spec, const std::string& name,
                                 double peak_abs_u_m);

}  // namespace bridgepound::run
