#pragma once
/// What an engineer checks on a bridge of several frames (BridgeSpec::frames), from an
/// analysis run with track_extremes: per frame its displacement, its bent's force,
/// ductility, residual displacement and plastic work; per hinge its closure and opening,
/// impacts or closings, restrainer force and the unseating check; per abutment what the
/// source study's bridge reports.

#include <optional>
#include <string>
#include <vector>

#include "bridgepound/run/response.hpp"

namespace bridgepound::run {

struct FrameResponse {
  std::string name;
  double period_s = 0.0;  ///< 2 pi sqrt(m / k) of the frame on its bent (every gap open)
  double max_x_m = 0.0, min_x_m = 0.0;
  double peak_abs_x_m = 0.0;
  double peak_velocity_m_s = 0.0;
  /// The bent's force at its peak deformation on its backbone (Response::pier_spring_N),
  /// and its dashpot's c max |x'|.
  double pier_spring_N = 0.0, pier_damper_N = 0.0;
  /// A yielding bent: u_y, ductility (peak / u_y), residual (1 - b) x_p and its own plastic
  /// work, F_y |dx_p| summed (exact: booked at each unloading and at the end).
  std::optional<PierYield> yield;
};

struct RestrainerResponse {
  double slack_m = 0.0;
  double force_N = 0.0;        ///< its largest: min(F_y, k (largest opening - slack)), exact
  int taut = 0;                ///< times it took up its slack
  double set_m = 0.0;          ///< its slack's growth (yielding only)
  double plastic_work_J = 0.0; ///< F_y set
};

struct HingeResponse {
  std::string name;
  model::ModelKind treatment = model::ModelKind::kGapSpring;
  double gap_m = 0.0;
  /// The largest relative displacements x_i - x_{i+1}: toward each other (closure) and
  /// apart (opening, -min), m; the closure beyond contact (models 1 and 3; 0 in model 2).
  double max_closure_m = 0.0, max_opening_m = 0.0, penetration_m = 0.0;
  int engagements = 0;  ///< closings (models 1, 3) or impacts (model 2)
  double spring_N = 0.0, damper_N = 0.0;  ///< models 1 and 3
  double period_ratio = 0.0;  ///< T_short / T_long of its two frames (Caltrans: >= 0.7)
  std::optional<RestrainerResponse> restrainer;
  /// A frame's bearings on the other's seat (elastic, or sliding at mu N), u = x_i - x_{i+1}.
  std::optional<BearingResponse> bearing;
  /// The opening against the seat's width (HingeSpec::seat_width_m).
  std::optional<SeatCheck> seat;
};

struct FramesResponse {
  std::vector<FrameResponse> frames;
  std::vector<HingeResponse> hinges;
  AbutmentResponse left, right;
  int left_engagements = 0, right_engagements = 0;  ///< closings or impacts at each abutment
  /// Where a gap is model 2's: the largest closing speed of an impact, m/s.
  std::optional<double> max_closing_speed_m_s;
};

/// Throws std::logic_error for an analysis without track_extremes or not of frames.
FramesResponse frames_response(const Analysis& a);

}  // namespace bridgepound::run
