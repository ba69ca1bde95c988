#include "bridgepound/run/run.hpp"

#include "bridgepound/core/error.hpp"

namespace bridgepound::run {

integrate::SolverSettings solver_settings(const model::BridgeSpec& bridge, const motion::GroundMotion& motion) {
  integrate::SolverSettings s;
  s.integrator = bridge.analysis.integrator;
  s.theta = bridge.analysis.theta;
  s.gamma = bridge.analysis.gamma;
  s.beta = bridge.analysis.beta;
  s.alpha = bridge.analysis.alpha;
  s.dt_s = bridge.analysis.dt_s > 0.0 ? bridge.analysis.dt_s : motion.dt_s;
  s.output_stride = bridge.analysis.output_stride;
  return s;
}

namespace {

/// The analysis of `record` (info: as read) prepared into `motion` (the caller's copy, or
/// the record itself, moved in).
Analysis analyze_motion(const model::BridgeSpec& bridge, model::ModelKind kind, motion::RecordInfo info,
                        motion::GroundMotion record, bool record_history, integrate::HistorySink* history_sink,
                        integrate::EventSink* event_sink) {
  Analysis a;
  a.bridge = bridge;
  a.model = model::build_model(bridge, kind);
  a.record = std::move(info);
  try {
    a.motion = motion::prepare(std::move(record), bridge.motion_scale, bridge.motion_duration_s, bridge.motion_pad_s);
  } catch (const InputError& e) {
    throw with_origin(bridge, e);
  }
  a.settings = solver_settings(bridge, a.motion);
  a.settings.record_history = record_history;
  a.settings.history_sink = record_history ? history_sink : nullptr;
  a.settings.track_extremes = true;  // the summary's forces and abutment displacements
  a.history_streamed = a.settings.history_sink != nullptr;
  a.settings.event_sink = event_sink;
  a.events_streamed = event_sink != nullptr;
  try {
    a.result = integrate::simulate(a.model, a.motion, a.settings);
    a.settings.history_sink = nullptr;  // the caller's, and done with: not kept in the result
    a.settings.event_sink = nullptr;
  } catch (const InputError& e) {
    throw with_origin(bridge, e);
  }
  return a;
}

}  // namespace

Analysis analyze(const model::BridgeSpec& bridge, model::ModelKind kind,
                 const motion::GroundMotion& record, bool record_history, integrate::HistorySink* history_sink,
                 integrate::EventSink* event_sink) {
  return analyze_motion(bridge, kind, motion::RecordInfo::of(record), record, record_history, history_sink,
                        event_sink);
}

motion::GroundMotion read_record(const model::BridgeSpec& bridge) {
  try {
    return motion::read_motion(bridge.motion);
  } catch (const InputError& e) {
    throw with_origin(bridge, e);
  }
}

InputError with_origin(const model::BridgeSpec& bridge, const InputError& e) {
  InputErrorInfo info = e.info();
  if (!info.file.empty() || info.key.empty()) return e;
  const auto it = bridge.origins.find(info.key);
  info.file = it != bridge.origins.end() ? it->second.file : bridge.file;
  if (it != bridge.origins.end()) info.line = it->second.line;
  return InputError(info);
}

Analysis analyze(const model::BridgeSpec& bridge, model::ModelKind kind, bool record_history,
                 integrate::HistorySink* history_sink, integrate::EventSink* event_sink) {
  motion::GroundMotion record = read_record(bridge);
  motion::RecordInfo info = motion::RecordInfo::of(record);
  return analyze_motion(bridge, kind, std::move(info), std::move(record), record_history, history_sink, event_sink);
}

}  // namespace bridgepound::run
