#pragma once
/// An element pushed through a deformation path (a cyclic test, as OpenSees'
/// testUniaxialMaterial does): the elements of a one-dof model, each between dof 0 and the
/// ground, lowered as every analysis lowers them, with the dof's displacement prescribed
/// point to point (linear between the points, one unit of time a segment, every other dof
/// and the accelerations 0). Every crossing of a switching function on the way (yield,
/// unloading, closing, opening, taut, slack) is located where it is, its element's rule
/// applied as in an analysis; where the path turns, a rule that waits for the rate to
/// change sign (unloading) acts at the turning point. The force is the springs' and the
/// constant forces' of the state (the dashpots left out: a rate-independent law).

#include <span>
#include <vector>

#include "bridgepound/integrate/simulate.hpp"
#include "bridgepound/model/model.hpp"

namespace bridgepound::integrate {

struct DrivenPoint {
  double u_m = 0.0;
  double force_N = 0.0;    ///< the elements' force resisting u (> 0 against u > 0)
  int path_index = 0;      ///< the path point at or after which it lies
  bool event = false;      ///< a crossing located between path points (kind: its kind)
  EventKind kind = EventKind::kClose;
};

struct DrivenPath {
  std::vector<DrivenPoint> points;  ///< every path point, and every event where it is
  double work_J = 0.0;              ///< integral of force du along the path (exact: linear between points)
  double stored_J = 0.0;            ///< the elements' strain energy at the end (at the start: 0)
  double plastic_J = 0.0;           ///< work - stored: what the path dissipated
  int events = 0;
};

/// The model's elements through `path_m` (at least 2 points; the first is where the path
/// starts, the elements' start rules applied there). Throws InputError for a model that is
/// not one dof or holds an impact pair (its law is about velocities, not a deformation).
DrivenPath drive(const model::Model& m, std::span<const double> path_m);

}  // namespace bridgepound::integrate
