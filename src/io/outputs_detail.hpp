#pragma once
// What outputs.cpp and frames_outputs.cpp share: summary.json's parts.

#include <nlohmann/json.hpp>

#include "bridgepound/run/response.hpp"

namespace bridgepound::io::detail {

/// An abutment's peaks as summary.json writes them (its seat included).
nlohmann::json abutment_json(const run::AbutmentResponse& s, model::ModelKind kind);

/// The frames' and hinges' keys of a bridge of frames as read ({value, unit, from} each).
nlohmann::json frames_bridge_json(const model::BridgeSpec& b);

/// summary.json's frames, hinges and abutments of a bridge of frames, into j.
void frames_summary(const run::Analysis& a, nlohmann::json& j);

}  // namespace bridgepound::io::detail
