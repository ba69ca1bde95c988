// An element pushed through a deformation path (include/bridgepound/integrate/drive.hpp):
// Engine::drive steps the prescribed displacement segment by segment, locating each
// switching function's crossing on the segment (the functions are linear in the
// displacement, and a rate's is constant on it) and applying the element's rule there.

#include "bridgepound/integrate/drive.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bridgepound/core/error.hpp"
#include "detail/engine.hpp"
#include "detail/ledger.hpp"
#include "detail/switching.hpp"

namespace bridgepound::integrate {

namespace detail {

double Engine::driven_force(std::uint32_t mask, const Kinematics& k) const {
  double r = 0.0;
  for_each_link(mask, [&](const Link& l) {
    double u = pair_u(l.a, l.b, k.x);
    if (l.has_offset) u += link_offset(l);
    const double f = l.k_N_per_m * u + l.force_N;
    r += l.a == 0 ? f : l.b == 0 ? -f : 0.0;
  });
  return r;
}

void Engine::drive(std::span<const double> path, DrivenPath& res) {
  RunResult out;
  out.engagements.assign(m_.labels.size(), 0);
  out.plastic_work_J.assign(m_.labels.size(), 0.0);
  Kinematics k;
  k.x = Vec::Zero(n_), k.v = Vec::Zero(n_), k.a = Vec::Zero(n_);
  k.x(0) = path[0], k.v(0) = path[1] - path[0];
  std::uint32_t mask = 0;
  for (std::size_t e = 0; e < low_.elements.size(); ++e) {
    const LoweredElement& el = low_.elements[e];
    if (el.start) mask |= el.start(*this, static_cast<int>(e), k) << el.first_bit;
  }
  system(mask);
  const double stored0 = strain(mask, k.x);
  const int nbits = static_cast<int>(low_.switches.size());
  double u_prev = path[0], f_prev = driven_force(mask, k);
  res.points.push_back({u_prev, f_prev, 0, false, EventKind::kClose});
  auto advance = [&](double u) {  // to u in the state as it is: the work on the way
    k.x(0) = u;
    const double f = driven_force(mask, k);
    res.work_J += 0.5 * (f + f_prev) * (u - u_prev);  // (the force is linear in u between points)
    u_prev = u, f_prev = f;
  };
  auto cross = [&](int bit, int index) {
    const std::size_t before = out.events.size();
    apply_switch(mask, bit, k, 0.0, out);
    if (out.events.size() > before) {  // (the force is continuous through every rule here)
      res.points.push_back({k.x(0), driven_force(mask, k), index, true, out.events.back().kind});
      ++res.events;
    }
    f_prev = driven_force(mask, k);
  };
  constexpr int kMaxCrossings = 1000;  // per segment: a rule that cannot settle is an error
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int index = static_cast<int>(i);
    const double u0 = path[i - 1], u1 = path[i];
    k.v(0) = u1 - u0;
    int crossings = 0;
    auto guard = [&] {
      if (++crossings > kMaxCrossings)
        throw NumericalError(fmt::format("the element's state does not settle on the path's segment {}", i), 0.0);
    };
    // The first crossing on the rest of the segment, where each function is linear in u (a
    // rate's constant: where the path turns, one below its tolerance already, a yielding
    // spring's that now unloads, crosses at the segment's start).
    for (;;) {
      const double from = k.x(0);
      Kinematics end = k;
      end.x(0) = u1;
      int first = -1;
      double at = 2.0;
      for (int b = 0; b < nbits; ++b) {
        const double g0 = switch_value(mask, b, k, 0.0), g1 = switch_value(mask, b, end, 0.0);
        if (!(g1 < -tolerance(mask, b))) continue;
        const double s = g0 <= 0.0 ? 0.0 : g0 / (g0 - g1);
        if (s < at) at = s, first = b;
      }
      if (first < 0) break;
      guard();
      advance(from + at * (u1 - from));
      cross(first, index);  // (its point is the event's)
    }
    advance(u1);
    res.points.push_back({u1, f_prev, index, false, EventKind::kClose});
  }
  out.energy.strain_J = strain(mask, k.x);
  for (std::size_t e = 0; e < low_.elements.size(); ++e)  // (what the elements' ends make of it)
    if (low_.elements[e].end) low_.elements[e].end(*this, static_cast<int>(e), mask, k, out);
  res.stored_J = out.energy.strain_J - stored0;
  res.plastic_J = res.work_J - res.stored_J;
}

}  // namespace detail

DrivenPath drive(const model::Model& m, std::span<const double> path_m) {
  if (m.dof() != 1 || !m.impacts.empty())
    throw InputError({"", 0, "element", "", "one dof and no impact pair: an element that a deformation can drive"});
  if (path_m.size() < 2) throw InputError({"", 0, "path", fmt::format("{} points", path_m.size()), "at least 2 points"});
  motion::GroundMotion still;
  still.source = "builtin:quiet", still.dt_s = 1.0, still.accel_m_s2 = {0.0, 0.0};
  SolverSettings s;
  s.dt_s = 1.0;
  s.record_history = false;
  detail::Engine engine(m, still, s);
  DrivenPath res;
  engine.drive(path_m, res);
  return res;
}

}  // namespace bridgepound::integrate
