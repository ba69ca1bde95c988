// The engine's public entry points (include/bridgepound/integrate/simulate.hpp): what a run
// refuses before it starts, the sub-steps a coarse step needs, and simulate() itself; the
// engine is detail::Engine (src/integrate/detail/engine.hpp).

#include "bridgepound/integrate/simulate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/limits.hpp"
#include "detail/engine.hpp"

namespace bridgepound::integrate {

const char* event_kind_name(EventKind kind) {
  switch (kind) {
    case EventKind::kClose: return "close";
    case EventKind::kOpen: return "open";
    case EventKind::kImpact: return "impact";
    case EventKind::kContactBegin: return "contact_begin";
    case EventKind::kContactEnd: return "contact_end";
    case EventKind::kTaut: return "taut";
    case EventKind::kSlack: return "slack";
    case EventKind::kYield: return "yield";
    case EventKind::kUnload: return "unload";
  }
  return "?";
}

double Energy::residual_J() const {
  return initial_J + input_J -
         (kinetic_J + strain_J + damping_J + impact_dissipated_J + equivalent_damper_J + plastic_J);
}

namespace {

std::pair<double, double> time_scales(const model::Model& model) {
  motion::GroundMotion quiet;
  quiet.dt_s = 1.0;
  quiet.accel_m_s2 = {0.0, 0.0};
  SolverSettings s;
  s.dt_s = 1.0;
  return detail::Engine(model, quiet, s).time_scales();
}

int substeps_for(const std::pair<double, double>& scales, double dt_s) {
  const auto [period, damping_time] = scales;
  const double h_max = std::min(kMaxStepOverPeriod * period, kMaxStepOverDampingTime * damping_time);
  if (!(dt_s > h_max)) return 1;
  const double n = std::ceil(dt_s / h_max * (1.0 - 1e-12));
  // An input the engine cannot take, not a failure along the way: a mass far too light for
  // its springs (an abutment of grams on the soil's stiffness) or a dashpot far too strong.
  if (n > 1e6)
    throw InputError({"", 0, "analysis.dt", fmt::format("{:g} s", dt_s),
                      fmt::format("a step that the model's shortest period ({:.3g} s) and damping time ({:.3g} s) "
                                  "divide into at most a million sub-steps: a mass far too light for its springs "
                                  "or a dashpot far too strong for its mass",
                                  period, damping_time)});
  return static_cast<int>(n);
}

}  // namespace

int substeps_needed(const model::Model& model, double dt_s) { return substeps_for(time_scales(model), dt_s); }

void check_run(const motion::GroundMotion& motion, const SolverSettings& settings) {
  const double dt = settings.dt_s, T = motion.analysis_end_s();
  const std::string dt_text = fmt::format("{}", dt);
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError({"", 0, "analysis.dt", dt_text, "expected a time step > 0"});
  if (dt > T * (1.0 + 1e-12))
    throw InputError({"", 0, "analysis.dt", dt_text,
                      fmt::format("a step no longer than the analysis ({} s); for fewer output rows, "
                                  "analysis.output_stride (--output-stride)",
                                  T)});
  if (settings.integrator == model::IntegratorKind::kExact) {
    // Exact only where every step lies between two samples of the record.
    const double k = motion.dt_s / dt;
    if (std::abs(k - std::round(k)) > 1e-9 * k || std::round(k) < 1.0)
      throw InputError({"", 0, "analysis.dt", dt_text,
                        fmt::format("the exact integrator needs dt = the record's dt ({} s) divided by a whole number "
                                    "(it steps on the record's samples); for coarser output, analysis.output_stride",
                                    motion.dt_s)});
  }
  const double steps = std::ceil(T / dt - 1e-9);
  if (steps > limits::kSteps)
    throw InputError({"", 0, "analysis.dt", dt_text,
                      fmt::format("at most {:g} steps in one analysis; dt = {} s over {} s makes {:.3g}", limits::kSteps,
                                  dt, T, steps)});
  if (settings.record_history && steps / settings.output_stride > limits::kHistoryRows)
    throw InputError({"", 0, "analysis.output_stride", fmt::format("{}", settings.output_stride),
                      fmt::format("at most {:g} history rows; {:.3g} steps need an output stride of at least {:.0f}, "
                                  "or no history (--no-history)",
                                  limits::kHistoryRows, steps, std::ceil(steps / limits::kHistoryRows))});
}

RunResult simulate(const model::Model& model, const motion::GroundMotion& motion,
                   const SolverSettings& settings) {
  if (motion.points() < 2) throw NumericalError("the ground motion has fewer than two samples", 0.0);
  check_run(motion, settings);
  // Steps too long for the fastest contact state are split into equal sub-steps; the
  // history is still written at the requested dt.
  const bool exact = settings.integrator == model::IntegratorKind::kExact;
  // The exact integrator is exact at any step; the others are split where too coarse.
  detail::Engine engine(model, motion, settings);
  const auto scales = engine.time_scales();
  const int n = settings.auto_substep && !exact ? substeps_for(scales, settings.dt_s) : 1;
  engine.set_step(settings.dt_s / n, settings.output_stride * n);
  engine.set_macro(n);
  RunResult r = engine.run();
  r.shortest_period_s = scales.first;
  r.shortest_damping_time_s = scales.second;
  r.substeps_per_step = n;
  r.steps = (r.steps + n - 1) / n;
  return r;
}

long step_count(double duration_s, double dt_s) {
  return std::max(1L, static_cast<long>(std::ceil(duration_s / dt_s - 1e-9)));
}

void EventTally::add(const Event* events, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const Event& e = events[i];
    ++count;
    contact_begins += e.kind == EventKind::kContactBegin;
    if (e.kind != EventKind::kImpact && e.kind != EventKind::kContactBegin) continue;
    max_deck_dv_m_s = std::max(max_deck_dv_m_s, std::abs(e.deck_v_after_m_s - e.deck_v_before_m_s));
    if (e.kind == EventKind::kImpact) max_impact_closing_m_s = std::max(max_impact_closing_m_s, e.closing_speed_m_s);
  }
}

EventTally tally_events(const RunResult& r) {
  EventTally t = r.streamed_events;
  t.add(r.events.data(), r.events.size());
  return t;
}

std::vector<double> sample_record(const motion::GroundMotion& motion, double dt_s) {
  if (!(dt_s > 0.0)) throw NumericalError("the time step must be > 0", 0.0);
  const long nsteps = step_count(motion.analysis_end_s(), dt_s);
  std::vector<double> out(static_cast<std::size_t>(nsteps + 1));
  motion::Excitation(motion).sample(dt_s, 0, 1, nsteps + 1, out.data());
  return out;
}

double shortest_period(const model::Model& model) { return time_scales(model).first; }

}  // namespace bridgepound::integrate
