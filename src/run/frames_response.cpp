#include "bridgepound/run/frames_response.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bridgepound::run {

namespace {

double period(double m, double k) { return k > 0.0 && m > 0.0 ? 2.0 * std::numbers::pi * std::sqrt(m / k) : 0.0; }

int label_of(const model::Model& m, const std::string& name) {
  const auto it = std::find(m.labels.begin(), m.labels.end(), name);
  return it == m.labels.end() ? -1 : static_cast<int>(it - m.labels.begin());
}

/// The gap (index into model.gaps) labelled `label`, or -1.
int gap_of(const model::Model& m, int label) {
  for (std::size_t i = 0; i < m.gaps.size(); ++i)
    if (m.gaps[i].label == label && label >= 0) return static_cast<int>(i);
  return -1;
}

std::optional<SeatCheck> seat(std::optional<double> width, bool minimum, double away) {
  if (!width) return std::nullopt;
  SeatCheck c;
  c.width_m = *width, c.minimum = minimum;
  c.displacement_m = std::max(0.0, away), c.margin_m = c.width_m - c.displacement_m, c.unseated = c.margin_m < 0.0;
  return c;
}

FrameResponse frame(const Analysis& a, std::size_t i) {
  const model::Model& m = a.model;
  const integrate::RunResult& r = a.result;
  const model::FrameSpec& f = a.bridge.frames[i];
  const auto d = static_cast<std::size_t>(m.frames[i]);
  FrameResponse o;
  o.name = f.name;
  o.period_s = period(f.mass_kg, f.pier.stiffness_N_per_m);
  o.max_x_m = r.x_max_m[d], o.min_x_m = r.x_min_m[d];
  o.peak_abs_x_m = std::max(std::abs(o.max_x_m), std::abs(o.min_x_m));
  o.peak_velocity_m_s = std::max(std::abs(r.v_max_m_s[d]), std::abs(r.v_min_m_s[d]));
  const double k = f.pier.stiffness_N_per_m, peak = o.peak_abs_x_m;
  o.pier_spring_N = k * peak;
  o.pier_damper_N = f.pier.damping(f.mass_kg) * o.peak_velocity_m_s;
  if (f.pier.yield_force_N) {
    const int label = label_of(m, f.name + "_pier");
    PierYield y;
    const double fy = *f.pier.yield_force_N, b = f.pier.post_yield_ratio;
    y.yield_displacement_m = fy / k;
    y.ductility = peak / y.yield_displacement_m;
    y.yielded = peak > y.yield_displacement_m;
    for (std::size_t p = 0; p < m.plastic_springs.size(); ++p)
      if (m.plastic_springs[p].label == label) y.residual_displacement_m = (1.0 - b) * r.plastic_offsets_m.at(p);
    y.plastic_work_J = r.plastic_work_J.at(static_cast<std::size_t>(label));
    if (y.yielded) o.pier_spring_N = fy + b * k * (peak - y.yield_displacement_m);
    o.yield = y;
  }
  return o;
}

HingeResponse hinge(const Analysis& a, std::size_t i, const std::vector<FrameResponse>& frames) {
  const model::Model& m = a.model;
  const integrate::RunResult& r = a.result;
  const model::HingeSpec& h = a.bridge.hinges[i];
  HingeResponse o;
  o.name = h.name;
  o.treatment = h.model ? static_cast<model::ModelKind>(*h.model) : m.kind;
  o.gap_m = h.gap_m;
  o.max_closure_m = std::max(0.0, r.pair_max_m.at(i));
  o.max_opening_m = std::max(0.0, -r.pair_min_m.at(i));
  const int label = label_of(m, h.name);
  o.engagements = r.engagements.at(static_cast<std::size_t>(label));
  if (const int g = gap_of(m, label); g >= 0) {
    const model::GapSpring& gs = m.gaps[static_cast<std::size_t>(g)];
    o.penetration_m = std::max(0.0, r.pair_max_m[i] - h.gap_m);
    o.spring_N = gs.stiffness_N_per_m * o.penetration_m;
    o.damper_N = gs.damping_N_s_per_m * r.gap_rate_max_m_s.at(static_cast<std::size_t>(g));
  }
  const double t1 = frames[i].period_s, t2 = frames[i + 1].period_s;
  o.period_ratio = t1 > 0.0 && t2 > 0.0 ? std::min(t1, t2) / std::max(t1, t2) : 0.0;
  if (h.restrainer) {
    const int rl = label_of(m, h.name + "_restrainer");
    const int g = gap_of(m, rl);
    RestrainerResponse c;
    c.slack_m = h.restrainer->slack_m;
    c.force_N = h.restrainer->stiffness_N_per_m * std::max(0.0, o.max_opening_m - c.slack_m);
    c.taut = r.engagements.at(static_cast<std::size_t>(rl));
    if (h.restrainer->yield_force_N) {
      // Its slack grows only while it is at F_y, so k times the largest stretch is its force
      // until then: the peak is that capped at F_y.
      c.force_N = std::min(c.force_N, *h.restrainer->yield_force_N);
      c.set_m = r.gap_sets_m.at(static_cast<std::size_t>(g));
      c.plastic_work_J = r.plastic_work_J.at(static_cast<std::size_t>(rl));
    }
    o.restrainer = c;
  }
  if (h.bearing) o.bearing = bearing_response(a, *h.bearing, h.name + "_bearing", std::max(o.max_closure_m, o.max_opening_m));
  o.seat = seat(h.seat_width_m, h.seat_width_minimum, o.max_opening_m);
  return o;
}

/// An abutment: its spring's (or soil's) peak force, closure beyond the gap, fill's set and
/// seat, as the source study's bridge reports them.
void abutment(const Analysis& a, model::Side side, AbutmentResponse& s, int& engagements) {
  const model::Model& m = a.model;
  const integrate::RunResult& r = a.result;
  const bool left = side == model::Side::kLeft;
  const model::AbutmentSpec& spec = left ? a.bridge.left : a.bridge.right;
  const auto end = static_cast<std::size_t>(left ? m.frames.front() : m.frames.back());
  const int label = label_of(m, left ? "abutment_left" : "abutment_right");
  engagements = r.engagements.at(static_cast<std::size_t>(label));
  // The frame moves toward the right abutment at x > 0 and toward the left at x < 0.
  const double toward = left ? -r.x_min_m[end] : r.x_max_m[end], away = left ? r.x_max_m[end] : -r.x_min_m[end];
  s.seat = seat(spec.seat_width_m, spec.seat_width_minimum, away);
  s.bearing = bearing_response(a, side, std::max(std::abs(r.x_max_m[end]), std::abs(r.x_min_m[end])));
  const int g = gap_of(m, label);
  if (m.kind == model::ModelKind::kClassicalImpact) {
    const auto d = static_cast<std::size_t>(left ? 0 : m.dof() - 1);  // its mass; the fill at x < 0 on the left
    s.displacement_into_fill_m = std::max(0.0, left ? -r.x_min_m[d] : r.x_max_m[d]);
    s.displacement_away_m = std::max(0.0, left ? r.x_max_m[d] : -r.x_min_m[d]);
    s.spring_N = spec.stiffness_N_per_m * *s.displacement_into_fill_m;
    s.spring_tension_N = spec.tension_stiffness_N_per_m * *s.displacement_away_m;
  } else {
    s.penetration_m = std::max(0.0, toward - spec.gap_m);
    s.spring_N = spec.stiffness_N_per_m * s.penetration_m;
    s.damper_N = m.gaps.at(static_cast<std::size_t>(g)).damping_N_s_per_m * r.gap_rate_max_m_s.at(static_cast<std::size_t>(g));
  }
  if (g >= 0 && m.gaps[static_cast<std::size_t>(g)].capacity_N > 0.0) {
    const double p = m.gaps[static_cast<std::size_t>(g)].capacity_N;
    s.backfill_set_m = r.gap_sets_m.at(static_cast<std::size_t>(g));
    s.backfill_plastic_work_J = r.plastic_work_J.at(static_cast<std::size_t>(label));
    const model::GapSpring& gs = m.gaps[static_cast<std::size_t>(g)];
    s.spring_N = gs.hyperbolic() ? model::envelope_force(gs, s.spring_N / gs.stiffness_N_per_m) : std::min(s.spring_N, p);
  }
}

}  // namespace

FramesResponse frames_response(const Analysis& a) {
  const auto& r = a.result;
  if (r.x_max_m.empty()) throw std::logic_error("run::frames_response needs an analysis run with track_extremes");
  if (a.bridge.frames.empty()) throw std::logic_error("run::frames_response: not a bridge of frames");
  FramesResponse o;
  for (std::size_t i = 0; i < a.bridge.frames.size(); ++i) o.frames.push_back(frame(a, i));
  for (std::size_t i = 0; i < a.bridge.hinges.size(); ++i) o.hinges.push_back(hinge(a, i, o.frames));
  abutment(a, model::Side::kLeft, o.left, o.left_engagements);
  abutment(a, model::Side::kRight, o.right, o.right_engagements);
  bool impacts = a.model.kind == model::ModelKind::kClassicalImpact;
  for (const auto& h : o.hinges) impacts = impacts || h.treatment == model::ModelKind::kClassicalImpact;
  if (impacts) o.max_closing_speed_m_s = integrate::tally_events(r).max_impact_closing_m_s;
  return o;
}

}  // namespace bridgepound::run
