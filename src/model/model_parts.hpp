#pragma once
// What the builders of models share (model.cpp: the source study's bridge; frames_model.cpp:
// a bridge of several frames).

#include "bridgepound/model/model.hpp"

namespace bridgepound::model::detail {

/// An InputError naming abutments.SIDE.KEY where `present` is false.
void require(const BridgeSpec& bridge, bool present, const char* side, const char* key, const char* why);

/// An abutment's passive capacity, N: 0 for a linear backfill.
double capacity(const AbutmentSpec& a);

/// An abutment's backfill law on the gap spring of its fill: whether it recovers its set,
/// and a hyperbolic one's fitted envelope and unloading stiffness.
void fill_law(GapSpring& g, const AbutmentSpec& a);

/// The pier on dof d: a ground spring k_p; yielding, bilinear with kinematic hardening as
/// the sum of a spring b k_p and an elastic-perfectly-plastic spring (1 - b) k_p yielding at
/// (1 - b) F_y (both ends at u_y = F_y / k_p: the bilinear law exactly), labelled `label`.
void add_pier(const PierSpec& p, int d, Model& m, int label);

/// The bearings on the abutments' seats (AbutmentSpec::bearing): from the deck's (the end
/// frames') dofs to the ground, a spring or (sliding) an elastic-perfectly-plastic spring
/// labelled bearing_left / bearing_right; added last, so the other elements keep their places.
void add_bearings(const BridgeSpec& b, int left_dof, int right_dof, Model& m);

/// The model of a bridge of several frames (BridgeSpec::frames).
Model build_frames_model(const BridgeSpec& bridge, ModelKind kind);

}  // namespace bridgepound::model::detail
