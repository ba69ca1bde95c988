#pragma once
/// Model 3's equivalent damper calibrated to model 2 (physics.md, Calibration): find
/// c_eq >= 0 with L3(T; c_eq) = L2(T) for the same bridge, record, scale and duration.
///
/// L3 is not monotone in c_eq (it rises from 0, peaks, and falls again as a stiff damper
/// locks the deck to the abutment), so the range is scanned in log c_eq to bracket every
/// sign change of L3 - L2, each bracket is refined by TOMS 748 (Boost.Math), and a bracket
/// across which L3 jumps (a gap closing that appears or vanishes with c_eq) is not a root.
/// Two roots can hide between two scanned points only around an extremum of L3 that the
/// scan sees on the wrong side of L2; each such sampled extremum is refined (find_roots).

#include <functional>
#include <vector>

#include "bridgepound/model/bridge_spec.hpp"
#include "bridgepound/run/agreement.hpp"
#include "bridgepound/run/run.hpp"

namespace bridgepound::calibrate {

/// What the scan's c is a ratio of: 2 sqrt(k_R m_d) (a bridge of frames: m of the frame on
/// the right abutment, and every gap's damper c_g = (c / that) 2 sqrt(k_g m_g), one shared
/// ratio: an abutment's k and the frame on it, a hinge's pounding stiffness and
/// m1 m2 / (m1 + m2)).
double damping_unit(const model::BridgeSpec& bridge);

struct Settings {
  /// Scanned range as damping ratios on the deck-on-abutment basis,
  /// zeta = c / (2 sqrt(k_R m_d)).
  double zeta_min = 1e-4;
  double zeta_max = 10.0;
  int scan_points = 13;             ///< log-spaced, ends included (2.4 a decade, and the refinement)
  double loss_rel_tol = 1e-9;       ///< |L3 - L2| / L2 at which a root is accepted
  int jobs = 1;                     ///< threads for the model-2 run and the scan (0: every core); results do not depend on it
  /// Where the integrator is not exact: the calibration repeated at dt/2, and a c_eq that
  /// moves by more than kStepCheckTolerance flagged (Result::step_check).
  bool step_check = true;
};

/// A c_eq that moves by more than this when dt is halved is flagged as not converged.
inline constexpr double kStepCheckTolerance = 0.02;

/// How sure a calibration is of its c_eq (physics.md, Calibration).
struct Certainty {
  /// dL3/dc at c_eq, J per N s/m, by central differences in ln c (c e^{+-1e-3}); NaN where
  /// not reached.
  double slope_J_per_N_s_m = 0.0;
  /// The two one-sided slopes differ by more than half: L3 is not smooth at c_eq (a closing
  /// appears or vanishes there), and the slope says little.
  bool smooth = true;
  /// The relative change of c_eq that a 1 % larger target L2 asks for: 0.01 L2 / (c_eq slope).
  double c_change_per_percent_target = 0.0;
};

/// The calibration repeated at half the step (integrators that are not exact).
struct StepCheck {
  bool done = false;              ///< false: the integrator is exact, or the check was not asked for
  double dt_s = 0.0;              ///< the halved step
  double c_eq_N_s_per_m = 0.0;    ///< its c_eq
  bool reached = false;
  double change_rel = 0.0;        ///< |c(dt/2) - c(dt)| / c(dt)
  bool converged = true;          ///< change_rel <= kStepCheckTolerance (and both reached alike)
};

struct ScanPoint {
  double c_N_s_per_m;
  double deck_loss_J;  ///< L3
};

struct Result {
  double target_deck_loss_J = 0.0;    ///< L2
  double c_eq_N_s_per_m = 0.0;        ///< the chosen root (the smallest), or the closest value
  double achieved_deck_loss_J = 0.0;  ///< L3 at c_eq
  std::vector<double> roots;          ///< every root found in the range, ascending
  bool reached = false;
  int model3_runs = 0;                ///< analyses of model 3 the search took
  std::vector<ScanPoint> scan;
  double zeta_deck_on_abutment = 0.0;
  double zeta_deck_on_pier = 0.0;
  double zeta_deck_on_pier_and_abutment = 0.0;
  double c_min_N_s_per_m = 0.0, c_max_N_s_per_m = 0.0;
  Certainty certainty;
  StepCheck step_check;
  run::Agreement agreement;
  run::Analysis model2;               ///< with history
  run::Analysis model3;               ///< at c_eq, with history
};

/// The roots of f on a scan (s[i], f[i] = f(s[i]), s ascending): every sign change between
/// neighbours refined by TOMS 748 to 1e-14 in s or until |f| <= accept / 100, and kept if
/// |f| <= accept there (else it is a jump, not a root). Before that, every sampled local
/// maximum below zero (minimum above zero) at an interior point is refined by Brent's
/// minimizer over its two intervals and, where it crosses zero, added to the scan: the
/// pair of roots around it is then bracketed too. Ascending; s and f gain those points.
std::vector<double> find_roots(const std::function<double(double)>& f, std::vector<double>& s,
                               std::vector<double>& fs, double accept);

/// Runs model 2 on `bridge`, then finds model 3's c_eq (the same on both sides). Throws
/// InputError / NumericalError as run::analyze does.
Result calibrate(const model::BridgeSpec& bridge, const motion::GroundMotion& record,
                 const Settings& settings = {});

/// The three damping ratios of physics.md for a coefficient c on a bridge.
struct Ratios {
  double deck_on_abutment, deck_on_pier, deck_on_pier_and_abutment;
};
Ratios damping_ratios(const model::BridgeSpec& bridge, double c_N_s_per_m);

}  // namespace bridgepound::calibrate
