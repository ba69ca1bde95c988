#include "bridgepound/run/run.hpp"

namespace bridgepound::run {

integrate::SolverSettings solver_settings(const model::BridgeSpec& bridge, const motion::GroundMotion& motion) {
  integrate::SolverSettings s;
  s.integrator = bridge.analysis.integrator;
  s.theta = bridge.analysis.theta;
  s.dt_s = bridge.analysis.dt_s > 0.0 ? bridge.analysis.dt_s : motion.dt_s;
  s.output_stride = bridge.analysis.output_stride;
  return s;
}

Analysis analyze(const model::BridgeSpec& bridge, model::ModelKind kind,
                 const motion::GroundMotion& record, bool record_history) {
  Analysis a;
  a.bridge = bridge;
  a.model = model::build_model(bridge, kind);
  a.record = record;
  a.motion = motion::prepare(record, bridge.motion_scale, bridge.motion_duration_s);
  a.settings = solver_settings(bridge, a.motion);
  a.settings.record_history = record_history;
  a.result = integrate::simulate(a.model, a.motion, a.settings);
  return a;
}

Analysis analyze(const model::BridgeSpec& bridge, model::ModelKind kind, bool record_history) {
  return analyze(bridge, kind, motion::read_motion(bridge.motion), record_history);
}

}  // namespace bridgepound::run
