#include "bridgepound/run/response.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bridgepound::run {

namespace {

double period(double m, double k) { return k > 0.0 && m > 0.0 ? 2.0 * std::numbers::pi * std::sqrt(m / k) : 0.0; }

/// A yielding backfill's gap (the model's gaps with a capacity: models 1 and 3's abutment
/// gaps, model 2's fills): its set, its plastic work P s (taken off the pier's), and its
/// peak force capped at the capacity (its set grows only while it is at the capacity, so k
/// times the largest closure is exact until then).
void backfill(const model::Model& m, const integrate::RunResult& r, Response& out) {
  for (std::size_t i = 0; i < m.gaps.size(); ++i) {
    const model::GapSpring& g = m.gaps[i];
    if (!(g.capacity_N > 0.0)) continue;
    AbutmentResponse& s = g.side == model::Side::kLeft ? out.left : out.right;
    s.backfill_set_m = r.gap_sets_m.at(i);
    if (g.hyperbolic()) {
      // Its largest closure is on its envelope; its plastic work W(d) - F(d)^2 / 2 K_ur there.
      const double d = s.spring_N / g.stiffness_N_per_m;  // (k times the largest closure)
      s.spring_N = model::envelope_force(g, d);
      s.backfill_plastic_work_J = model::envelope_work(g, d) - 0.5 * s.spring_N * s.spring_N / g.unload_stiffness_N_per_m;
    } else {
      s.backfill_plastic_work_J = g.capacity_N * r.gap_sets_m[i];
      s.spring_N = std::min(s.spring_N, g.capacity_N);
    }
    if (out.pier_yield) out.pier_yield->plastic_work_J -= *s.backfill_plastic_work_J;
  }
}

}  // namespace

std::optional<BearingResponse> bearing_response(const Analysis& a, model::Side side, double peak_abs_x_m) {
  const model::AbutmentSpec& spec = side == model::Side::kLeft ? a.bridge.left : a.bridge.right;
  if (!spec.bearing) return std::nullopt;
  return bearing_response(a, *spec.bearing, side == model::Side::kLeft ? "bearing_left" : "bearing_right", peak_abs_x_m);
}

BearingResponse bearing_response(const Analysis& a, const model::BearingSpec& spec, const std::string& name,
                                 double peak_abs_u_m) {
  const auto& labels = a.model.labels;
  const auto it = std::find(labels.begin(), labels.end(), name);
  const auto label = static_cast<std::size_t>(it - labels.begin());
  BearingResponse o;
  o.stiffness_N_per_m = spec.stiffness_N_per_m;
  o.slip_force_N = spec.slip_force_N;
  o.force_N = o.stiffness_N_per_m * peak_abs_u_m;
  if (o.slip_force_N) {
    o.slid = a.result.engagements.at(label) > 0;
    if (o.slid) o.force_N = *o.slip_force_N;
    o.plastic_work_J = a.result.plastic_work_J.at(label);
    for (std::size_t p = 0; p < a.model.plastic_springs.size(); ++p)
      if (a.model.plastic_springs[p].label == static_cast<int>(label)) o.slip_m = a.result.plastic_offsets_m.at(p);
  }
  return o;
}

Periods periods(const model::BridgeSpec& b, model::ModelKind kind) {
  Periods p;
  const double md = b.deck_mass_kg, kp = b.pier_stiffness_N_per_m;
  p.deck_on_pier_s = period(md, kp);
  p.deck_on_pier_and_right_abutment_s = period(md, kp + b.right.stiffness_N_per_m);
  p.deck_on_pier_and_left_abutment_s = period(md, kp + b.left.stiffness_N_per_m);
  if (kind == model::ModelKind::kClassicalImpact && b.right.mass_kg && b.left.mass_kg) {
    p.right_abutment_on_soil_s = period(*b.right.mass_kg, b.right.stiffness_N_per_m);
    p.right_abutment_on_soil_tension_s = period(*b.right.mass_kg, b.right.tension_stiffness_N_per_m);
    p.left_abutment_on_soil_s = period(*b.left.mass_kg, b.left.stiffness_N_per_m);
    p.left_abutment_on_soil_tension_s = period(*b.left.mass_kg, b.left.tension_stiffness_N_per_m);
    p.deck_with_right_abutment_s = period(md + *b.right.mass_kg, kp + b.right.stiffness_N_per_m);
    p.deck_with_left_abutment_s = period(md + *b.left.mass_kg, kp + b.left.stiffness_N_per_m);
  }
  return p;
}

Response response(const Analysis& a) {
  const auto& r = a.result;
  if (r.x_max_m.empty()) throw std::logic_error("run::response needs an analysis run with track_extremes");
  const auto& m = a.model;
  const auto& b = a.bridge;
  Response out;
  out.periods = periods(b, m.kind);
  const int d = m.deck;
  out.pier_spring_N = b.pier_stiffness_N_per_m * r.deck_peak_abs_x_m;
  if (b.pier_yield_force_N) {
    PierYield y;
    const double fy = *b.pier_yield_force_N, hr = b.pier_post_yield_ratio;
    y.yield_displacement_m = b.pier_yield_displacement();
    y.ductility = r.deck_peak_abs_x_m / y.yield_displacement_m;
    y.yielded = r.deck_peak_abs_x_m > y.yield_displacement_m;
    // model.plastic_springs[0] is the pier's (add_pier).
    y.residual_displacement_m = (1.0 - hr) * r.plastic_offsets_m.at(0);
    y.plastic_work_J = r.energy.plastic_J;  // (less the fills' below: backfill)
    if (y.yielded) out.pier_spring_N = fy + hr * b.pier_stiffness_N_per_m * (r.deck_peak_abs_x_m - y.yield_displacement_m);
    out.pier_yield = y;
  }
  out.pier_damper_N = b.pier_damping() * std::max(std::abs(r.v_max_m_s[d]), std::abs(r.v_min_m_s[d]));
  // Seats: the deck moves away from the right abutment at x < 0 and from the left at x > 0.
  auto seat = [](const model::AbutmentSpec& a, double away) -> std::optional<SeatCheck> {
    if (!a.seat_width_m) return std::nullopt;
    SeatCheck c;
    c.width_m = *a.seat_width_m, c.minimum = a.seat_width_minimum;
    c.displacement_m = std::max(0.0, away), c.margin_m = c.width_m - c.displacement_m, c.unseated = c.margin_m < 0.0;
    return c;
  };
  out.right.seat = seat(b.right, -r.deck_min_x_m);
  out.left.seat = seat(b.left, r.deck_max_x_m);
  for (const auto side : {model::Side::kLeft, model::Side::kRight}) {
    AbutmentResponse& s = side == model::Side::kLeft ? out.left : out.right;
    s.bearing = bearing_response(a, side, r.deck_peak_abs_x_m);
    if (s.bearing && out.pier_yield) out.pier_yield->plastic_work_J -= s.bearing->plastic_work_J;  // (its own)
  }
  if (m.kind == model::ModelKind::kClassicalImpact) {
    // dofs 0 = left abutment, 2 = right; the fill is x > 0 on the right and x < 0 on the left.
    auto soil = [&](AbutmentResponse& s, const model::AbutmentSpec& spec, double into, double away) {
      s.displacement_into_fill_m = std::max(0.0, into);
      s.displacement_away_m = std::max(0.0, away);
      s.spring_N = spec.stiffness_N_per_m * *s.displacement_into_fill_m;
      s.spring_tension_N = spec.tension_stiffness_N_per_m * *s.displacement_away_m;
    };
    soil(out.right, b.right, r.x_max_m[2], -r.x_min_m[2]);
    soil(out.left, b.left, -r.x_min_m[0], r.x_max_m[0]);
    backfill(m, r, out);
    // (m max|dv| is max(m |dv|) to the last bit: rounding is monotone.)
    const integrate::EventTally events = integrate::tally_events(r);
    out.max_impact_impulse_N_s = m.masses[d].mass_kg * events.max_deck_dv_m_s;
    out.max_closing_speed_m_s = events.max_impact_closing_m_s;
    return out;  // (the impacts keep every separation >= 0: no penetration)
  }
  // Models 1 and 3: gaps[0] is the right abutment (closed while x_d > g_R), gaps[1] the left.
  const double right = std::max(0.0, r.deck_max_x_m - b.right.gap_m), left = std::max(0.0, -r.deck_min_x_m - b.left.gap_m);
  out.right.penetration_m = right, out.left.penetration_m = left;
  out.right.spring_N = m.gaps[0].stiffness_N_per_m * right;
  out.left.spring_N = m.gaps[1].stiffness_N_per_m * left;
  out.right.damper_N = m.gaps[0].damping_N_s_per_m * r.gap_rate_max_m_s[0];
  out.left.damper_N = m.gaps[1].damping_N_s_per_m * r.gap_rate_max_m_s[1];
  backfill(m, r, out);
  return out;
}

}  // namespace bridgepound::run
