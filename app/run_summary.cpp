// What `run` prints (run_summary.hpp).

#include "run_summary.hpp"

#include <fmt/format.h>

#include "bridgepound/run/frames_response.hpp"
#include "bridgepound/run/response.hpp"

namespace bridgepound::cli {

std::string integrator_text(const integrate::SolverSettings& s) {
  std::string t = model::integrator_name(s.integrator);
  if (s.integrator == model::IntegratorKind::kWilsonTheta) t += fmt::format(" (theta = {})", s.theta);
  return t;
}

namespace {

void print_frames(const run::Analysis& a, const ConsoleUnits& u);

/// A seat's bearings: their stiffness and largest force, and whether they slid.
void print_bearing(const char* indent, const char* name, const run::BearingResponse& b, const ConsoleUnits& u) {
  fmt::print("{}{} bearings: {}, largest force {}", indent, name, u.stiffness(b.stiffness_N_per_m), u.force(b.force_N));
  if (b.slip_force_N)
    fmt::print("; {} at {} (slip {} at the end, friction work {})", b.slid ? "slid" : "did not slide",
               u.force(*b.slip_force_N), u.length(b.slip_m), u.energy(b.plastic_work_J));
  fmt::print("\n");
}

}  // namespace

void print_run_summary(const run::Analysis& a, const std::filesystem::path& dir, const ConsoleUnits& u) {
  const auto& r = a.result;
  const auto& e = r.energy;
  const bool impacts = a.model.kind == model::ModelKind::kClassicalImpact;
  fmt::print("{} ({}), {} s of {} at dt = {} s, {} integrator\n", model::model_name(a.model.kind),
             a.bridge.title.empty() ? a.bridge.file : a.bridge.title, r.duration_s, a.record.source, a.settings.dt_s,
             integrator_text(a.settings));
  if (!a.bridge.frames.empty()) {
    print_frames(a, u);
  } else {
    fmt::print("  deck peak |x| = {} at t = {:.3f} s  (max {}, min {})\n", u.length(r.deck_peak_abs_x_m),
               r.deck_peak_time_s, u.length(r.deck_max_x_m), u.length(r.deck_min_x_m));
    if (impacts)
      fmt::print("  impacts: {} left, {} right; impact dissipation {}, deck loss L2 {}\n", r.impacts_left,
                 r.impacts_right, u.energy(e.impact_dissipated_J), u.energy(e.deck_impact_loss_J));
    else
      fmt::print("  gap closings: {} left, {} right\n", r.closures_left, r.closures_right);
    if (a.model.kind == model::ModelKind::kEquivalentDamper)
      fmt::print("  equivalent damper energy L3 {} ({} left, {} right, {})\n", u.energy(e.equivalent_damper_J),
                 u.damping(a.model.gaps[1].damping_N_s_per_m), u.damping(a.model.gaps[0].damping_N_s_per_m),
                 a.model.damper == model::DamperVariant::kPlain ? "plain" : "compression-only");
    if (!r.x_max_m.empty()) {
      const auto p = run::response(a);
      fmt::print("  periods: deck on pier {:.4g} s; with the right abutment closed {:.4g} s, the left {:.4g} s",
                 p.periods.deck_on_pier_s, p.periods.deck_on_pier_and_right_abutment_s,
                 p.periods.deck_on_pier_and_left_abutment_s);
      if (impacts)
        fmt::print("; abutment mass on its soil {:.4g} s (right), {:.4g} s (left)", *p.periods.right_abutment_on_soil_s,
                   *p.periods.left_abutment_on_soil_s);
      fmt::print("\n");
      fmt::print("  peak forces: pier {} (spring) and {} (damper)", u.force(p.pier_spring_N), u.force(p.pier_damper_N));
      fmt::print("; right abutment {} ({})", u.force(p.right.spring_N), impacts ? "soil spring" : "spring");
      if (a.model.kind == model::ModelKind::kEquivalentDamper) fmt::print(" and {} (damper)", u.force(p.right.damper_N));
      fmt::print("; left abutment {} ({})", u.force(p.left.spring_N), impacts ? "soil spring" : "spring");
      if (a.model.kind == model::ModelKind::kEquivalentDamper) fmt::print(" and {} (damper)", u.force(p.left.damper_N));
      fmt::print("\n");
      for (const auto& [name, side] : {std::pair{"right", &p.right}, std::pair{"left", &p.left}})
        if (side->backfill_set_m)
          fmt::print("  {} backfill: {} (set {}, by which its gap has grown; plastic work {})\n", name,
                     *side->backfill_set_m > 0.0 ? "yielded" : "elastic", u.length(*side->backfill_set_m),
                     u.energy(*side->backfill_plastic_work_J));
      for (const auto& [name, side] : {std::pair{"right", &p.right}, std::pair{"left", &p.left}})
        if (side->bearing) print_bearing("  ", name, *side->bearing, u);
      for (const auto& [name, side] : {std::pair{"right", &p.right}, std::pair{"left", &p.left}})
        if (side->seat)
          fmt::print("  {} seat: {} ({}), the deck {} away from it: margin {}{}\n", name, u.length(side->seat->width_m),
                     side->seat->minimum ? "the AASHTO minimum" : "given", u.length(side->seat->displacement_m),
                     u.length(side->seat->margin_m), side->seat->unseated ? " - UNSEATED" : "");
      if (p.pier_yield)
        fmt::print("  pier: {} (yield at {}); ductility {:.4g}, residual displacement {}, plastic work {}\n",
                   p.pier_yield->yielded ? "yielded" : "elastic", u.length(p.pier_yield->yield_displacement_m),
                   p.pier_yield->ductility, u.length(p.pier_yield->residual_displacement_m),
                   u.energy(p.pier_yield->plastic_work_J));
      if (impacts) {
        fmt::print("  largest impact: closing speed {}, impulse on the deck {}\n", u.velocity(*p.max_closing_speed_m_s),
                   u.impulse(*p.max_impact_impulse_N_s));
        fmt::print("  abutment masses: right {} into the fill ({} away), left {} into the fill ({} away)\n",
                   u.length(*p.right.displacement_into_fill_m), u.length(*p.right.displacement_away_m),
                   u.length(*p.left.displacement_into_fill_m), u.length(*p.left.displacement_away_m));
      }
    }
  }
  fmt::print("  energy: input {}, damping {}{}, balance error {:.2e} (relative)\n", u.energy(e.input_J),
             u.energy(e.damping_J), model::yields(a.model) ? ", plastic " + u.energy(e.plastic_J) : std::string(),
             r.balance_error_rel);
  if (r.substeps_per_step > 1)
    fmt::print("  note: each step was split into {} sub-steps (h = {:.3g} s) in the contact states that need it "
               "(shortest period {:.4g} s, shortest damping time {:.3g} s)\n",
               r.substeps_per_step, a.settings.dt_s / r.substeps_per_step, r.shortest_period_s,
               r.shortest_damping_time_s);
  fmt::print("  results in {}/\n", dir.string());
}

namespace {

void print_frames(const run::Analysis& a, const ConsoleUnits& u) {
  const auto& e = a.result.energy;
  if (a.result.x_max_m.empty()) return;
  const run::FramesResponse p = run::frames_response(a);
  for (const auto& f : p.frames) {
    fmt::print("  {}: peak |x| {} (max {}, min {}), T = {:.4g} s on its bent; bent force {}", f.name,
               u.length(f.peak_abs_x_m), u.length(f.max_x_m), u.length(f.min_x_m), f.period_s, u.force(f.pier_spring_N));
    if (f.yield)
      fmt::print("; {} (u_y {}), ductility {:.4g}, residual {}, plastic work {}", f.yield->yielded ? "yielded" : "elastic",
                 u.length(f.yield->yield_displacement_m), f.yield->ductility, u.length(f.yield->residual_displacement_m),
                 u.energy(f.yield->plastic_work_J));
    fmt::print("\n");
  }
  for (const auto& h : p.hinges) {
    const bool impacts = h.treatment == model::ModelKind::kClassicalImpact;
    fmt::print("  {} ({}, gap {}): {} {}, closure {} and opening {} at most; frame period ratio {:.3g}{}", h.name,
               model::model_name(h.treatment), u.length(h.gap_m), h.engagements, impacts ? "impacts" : "closings",
               u.length(h.max_closure_m), u.length(h.max_opening_m), h.period_ratio,
               h.period_ratio > 0.0 && h.period_ratio < 0.7 ? " (below Caltrans' 0.7: out of phase)" : "");
    if (!impacts) fmt::print("; spring {}", u.force(h.spring_N));
    fmt::print("\n");
    if (h.restrainer)
      fmt::print("    restrainer: taut {} times, peak force {}, slack grown by {} (plastic work {})\n", h.restrainer->taut,
                 u.force(h.restrainer->force_N), u.length(h.restrainer->set_m), u.energy(h.restrainer->plastic_work_J));
    if (h.bearing) print_bearing("    ", "its", *h.bearing, u);
    if (h.seat)
      fmt::print("    seat: {} ({}), opened {}: margin {}{}\n", u.length(h.seat->width_m),
                 h.seat->minimum ? "the AASHTO minimum" : "given", u.length(h.seat->displacement_m),
                 u.length(h.seat->margin_m), h.seat->unseated ? " - UNSEATED" : "");
  }
  const bool impacts = a.model.kind == model::ModelKind::kClassicalImpact;
  for (const auto& [name, s, n] : {std::tuple{"left", &p.left, p.left_engagements}, std::tuple{"right", &p.right, p.right_engagements}}) {
    fmt::print("  {} abutment: {} {}, {} {}", name, n, impacts ? "impacts" : "closings", u.force(s->spring_N),
               impacts ? "(soil spring)" : "(spring)");
    if (s->backfill_set_m)
      fmt::print("; backfill {} (set {}, plastic work {})", *s->backfill_set_m > 0.0 ? "yielded" : "elastic",
                 u.length(*s->backfill_set_m), u.energy(*s->backfill_plastic_work_J));
    fmt::print("\n");
    if (s->bearing) print_bearing("    ", "its", *s->bearing, u);
    if (s->seat)
      fmt::print("    seat: {} ({}), the frame {} away from it: margin {}{}\n", u.length(s->seat->width_m),
                 s->seat->minimum ? "the AASHTO minimum" : "given", u.length(s->seat->displacement_m),
                 u.length(s->seat->margin_m), s->seat->unseated ? " - UNSEATED" : "");
  }
  if (e.impact_dissipated_J > 0.0 || impacts)
    fmt::print("  impacts: dissipation {}, the frames' loss {}{}\n", u.energy(e.impact_dissipated_J),
               u.energy(e.deck_impact_loss_J),
               p.max_closing_speed_m_s ? ", largest closing speed " + u.velocity(*p.max_closing_speed_m_s) : std::string());
  if (e.equivalent_damper_J > 0.0) fmt::print("  equivalent dampers: {}\n", u.energy(e.equivalent_damper_J));
}

}  // namespace

}  // namespace bridgepound::cli
