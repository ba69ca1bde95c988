#pragma once
/// One analysis as the command line runs it: bridge -> model, record -> prepared motion,
/// solver settings, the run, and what it writes.

#include <string>

#include "bridgepound/core/error.hpp"

#include "bridgepound/integrate/simulate.hpp"
#include "bridgepound/model/bridge_spec.hpp"
#include "bridgepound/model/model.hpp"
#include "bridgepound/motion/ground_motion.hpp"

namespace bridgepound::run {

/// Everything one analysis used and produced; the inputs are echoed into summary.json.
struct Analysis {
  model::BridgeSpec bridge;
  model::Model model;
  motion::RecordInfo record;     ///< as read (its values: in motion, scaled and cut)
  motion::GroundMotion motion;   ///< scaled and truncated: what was applied
  integrate::SolverSettings settings;
  integrate::RunResult result;
  bool history_streamed = false;  ///< the history went to a HistorySink, not result.history
  bool events_streamed = false;   ///< the events went to an EventSink, not result.events
};

/// Reads the bridge's record; an error is given the file and line (or option) where the
/// motion key was written.
motion::GroundMotion read_record(const model::BridgeSpec& bridge);

/// `e` with the file and line of its key filled in from `bridge.origins` (or the bridge
/// file) where the error did not say where the key came from.
InputError with_origin(const model::BridgeSpec& bridge, const InputError& e);

/// The solver settings a bridge asks for (dt defaults to the record's).
integrate::SolverSettings solver_settings(const model::BridgeSpec& bridge, const motion::GroundMotion& motion);

/// Reads the record, builds the model and runs it. `record_history` false: summary and
/// events only. Throws InputError / NumericalError.
/// With a `history_sink`, the history rows go there as they are made (run: history.csv
/// streamed to disk) and result.history stays empty.
/// With an `event_sink`, the events go there in blocks as they are made (run: events.csv
/// streamed) and result.events stays empty (result.streamed_events tallies them).
Analysis analyze(const model::BridgeSpec& bridge, model::ModelKind kind, bool record_history = true,
                 integrate::HistorySink* history_sink = nullptr, integrate::EventSink* event_sink = nullptr);

/// The same with a record already read (sweeps and calibrations read it once).
Analysis analyze(const model::BridgeSpec& bridge, model::ModelKind kind,
                 const motion::GroundMotion& record, bool record_history = true,
                 integrate::HistorySink* history_sink = nullptr, integrate::EventSink* event_sink = nullptr);

}  // namespace bridgepound::run
