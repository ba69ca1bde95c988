#pragma once
// What outputs.cpp and frames_outputs.cpp share: summary.json's parts.

#include <nlohmann/json.hpp>

#include <string>

#include "bridgepound/run/response.hpp"

namespace bridgepound::io::detail {

/// Where a key of the bridge was written ("FILE:LINE", the option), or `otherwise`.
std::string origin_text(const model::BridgeSpec& b, const std::string& key, const char* otherwise);
/// j[key] = {value, unit, from}: one key of the bridge as read (bridge_json).
void put_echo(nlohmann::json& j, const std::string& key, nlohmann::json value, const char* unit, std::string origin);

/// An abutment's peaks as summary.json writes them (its seat included).
nlohmann::json abutment_json(const run::AbutmentResponse& s, model::ModelKind kind);
/// A seat's or a hinge's bearings (run::BearingResponse).
nlohmann::json bearing_json(const run::BearingResponse& g);

/// The frames' and hinges' keys of a bridge of frames as read ({value, unit, from} each).
nlohmann::json frames_bridge_json(const model::BridgeSpec& b);

/// summary.json's frames, hinges and abutments of a bridge of frames, into j.
void frames_summary(const run::Analysis& a, nlohmann::json& j);

}  // namespace bridgepound::io::detail
