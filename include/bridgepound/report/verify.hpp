#pragma once
/// `bridgepound verify`: every integrator against the exact one, on all three models with
/// their events, over a series of dt; the fitted order and a convergence plot.

#include <filesystem>
#include <string>
#include <vector>

#include "bridgepound/model/bridge_spec.hpp"
#include "bridgepound/motion/ground_motion.hpp"

namespace bridgepound::report {

struct VerifyRow {
  std::string model;       ///< model name
  std::string integrator;  ///< e.g. "newmark (average acceleration)"
  std::vector<double> dt_s;
  std::vector<double> peak_error_m;     ///< |peak deck displacement - exact|
  std::vector<double> energy_error_J;   ///< |final deck energy - exact|
  double peak_order = 0.0;              ///< least-squares slope of log error on log dt, finest 4 halvings
  double energy_order = 0.0;
  double exact_peak_m = 0.0;
};

/// Runs the study on `bridge` under `motion` (prepared). dt series: the record's dt
/// divided by 2, 4, ..., 2^levels. Model 3 uses the bridge's damper (or 2e6 N s/m if none).
std::vector<VerifyRow> verify(const model::BridgeSpec& bridge, const motion::GroundMotion& motion, int levels = 7);

/// Writes verify.csv, and a convergence figure per model (PNG where gnuplot is there),
/// into `dir`; returns the table as text for the terminal.
std::string write_verify(const std::vector<VerifyRow>& rows, const std::filesystem::path& dir, bool figures);

}  // namespace bridgepound::report
