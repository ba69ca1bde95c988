// The run (docs/theory.md §5): its start, then step by step a stretch of whole steps by the
// state's recurrence kernel while clear of every event, and the step it stops at by the
// general path: a trial step, the first switching function's crossing in it located, the
// step cut there, the element's crossing rule applied, on from there until the step's end.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "detail/engine.hpp"
#include "detail/ledger.hpp"
#include "detail/locate_crossing.hpp"
#include "detail/switching.hpp"

namespace bridgepound::integrate::detail {

void Engine::step(std::uint32_t mask, const Kinematics& k0, double t, double h, Kinematics& k1, bool nominal) {
  StateSystem& sys = systems_[mask];
  if (sys.diagonal && s_.integrator == model::IntegratorKind::kWilsonTheta) {
    // wilson_step's diagonal branch straight from and to full coordinates (most of
    // event location's probe steps: a free model 2, and every one-dof state).
    const WilsonCoef c(s_.theta, h);
    const double ag0 = ag_(t), ag_theta = ag0 + s_.theta * (ag_(t + h) - ag0);
    const int r = sys.r;
    double z[3 * kMaxDof];  // (q, q', q''), r values each
    for (int j = 0; j < r; ++j) {
      const int i = sys.master[j];
      Stepper::wilson_dof(sys, j, c, ag_theta, sys.fr(j), k0.x(i), k0.v(i), k0.a(i), z[j], z[r + j], z[2 * r + j]);
    }
    expand_reduced(sys, r, z, k1);
    return;
  }
  Vec q1, qd1, qdd1;
  stepper_.reduced_step(sys, sys.fr, reduce(sys, k0.x), reduce(sys, k0.v), reduce(sys, k0.a), ag_(t), ag_(t + h), h,
                        nominal, q1, qd1, qdd1);
  expand(sys, q1, qd1, qdd1, k1);
}

std::uint32_t Engine::start_state(Kinematics& k, RunResult& out) {
  k.x = Vec::Zero(n_), k.v = Vec::Zero(n_), k.a = Vec::Zero(n_);
  for (int i = 0; i < n_; ++i) k.x(i) = m_.initial_x_m[i], k.v(i) = m_.initial_v_m_s[i];
  std::uint32_t mask = 0;
  for (std::size_t e = 0; e < low_.elements.size(); ++e) {
    const LoweredElement& el = low_.elements[e];
    if (el.start) mask |= el.start(*this, static_cast<int>(e), k) << el.first_bit;
  }
  system(mask);
  equilibrium(mask, k, 0.0);
  energy_.initial_J = kinetic(k.v) + strain(mask, k.x);
  note_step_end(k, 0.0, mask, out);
  if (s_.record_history && !s_.history_sink) {
    const std::size_t rows = static_cast<std::size_t>(out.steps / s_.output_stride + 2);
    out.history.t_s.reserve(rows);
    out.history.x_m.reserve(rows * n_);
    out.history.v_m_s.reserve(rows * n_);
    out.history.deck_energy_J.reserve(rows);
    out.history.energy.reserve(rows);
  }
  if (s_.record_history) record(k, 0.0, out);
  return mask;
}

long Engine::kernel_stretch(std::uint32_t mask, Kinematics& k, double& t, long n, long nsteps, RunResult& out) {
  const long n0 = n;
  if (SharedStart* shared = n0 == 0 ? shared_start(mask) : nullptr) {
    // The first kernel run, as another analysis made it, or made here and kept.
    StartState st;
    start_key(mask, k, st);
    if (shared->kept().find(st)) {
      resume(st, k, t, n, out);
    } else {
      n = kernel_steps(mask, k, t, n, nsteps - 1, out);
      capture(k, t, n, out, st);
      shared->kept().keep(st);
    }
  } else {
    n = kernel_steps(mask, k, t, n, nsteps - 1, out);
  }
  out.kernel_steps += n - n0;
  return n;
}

double Engine::locate_switch(std::uint32_t mask, int i, const Kinematics& k, const Kinematics& trial, double t,
                             double h, Kinematics& probe, double& probed) {
  probed = -1.0;
  double end = h;  // the bracket's far end: the step end, or an interior dip
  const double at_end = switch_value(mask, i, trial, t + h);
  if (at_end >= -tolerance(mask, i)) {
    // Valid at both ends; a grazing crossing may still dip inside the step.
    if (!s_.locate_events || !interior_dip(mask, i, k, trial, h, end)) return -1.0;
  }
  if (!s_.locate_events) return h;  // switched at the step's end
  const double offset = std::min(switch_value(mask, i, k, t), 0.0);
  auto f = [&](double tau) {
    step(mask, k, t, tau, probe, false);
    probed = tau;
    return switch_value(mask, i, probe, t + tau) - offset;
  };
  // At the step's end the trial step is that probe already (end < h: an interior dip).
  double f0 = switch_value(mask, i, k, t) - offset, fh = end == h ? at_end - offset : f(end);
  double lo = 0.0, hi = 0.0;
  // The step's cubic for this function, where it is one: first guesses, no steps.
  double g[4] = {0.0, 0.0, 0.0, 0.0};
  const bool cubic = switch_cubic(mask, i, k, trial, h, g, true);
  auto gc = [&](double s) { return g[0] - offset + s * (g[1] + s * (g[2] + s * g[3])); };
  if (!(f0 > 0.0) && fh < 0.0 && cubic) {
    // Starting on the boundary: try the cubic's highest point inside the bracket first.
    double roots[2];
    const int nr = quadratic_roots(3.0 * g[3], 2.0 * g[2], g[1], h, roots);
    for (int r = 0; r < nr; ++r) {
      const double s = roots[r];
      if (!(s > 0.0 && s < end && gc(s) > 0.0)) continue;
      const double fs = f(s);
      if (fs > 0.0) {
        lo = s, f0 = fs;
        break;
      }
    }
  }
  if (!(f0 > 0.0) && fh < 0.0) {
    // Starting on the boundary (just after this element's own event): if the motion
    // first moves into the valid side, the crossing is a later one; look for a point
    // inside the bracket on the valid side.
    for (double sfrac = 0.5; sfrac > 1e-9; sfrac *= 0.5) {
      const double fs = f(sfrac * end);
      if (fs > 0.0) {
        lo = sfrac * end, f0 = fs;
        break;
      }
    }
  }
  if (f0 > 0.0 && fh < 0.0) {
    double guess = std::numeric_limits<double>::quiet_NaN(), slope = guess;
    if (cubic && gc(lo) > 0.0 && gc(end) < 0.0) {
      // The cubic's crossing by regula falsi and Newton on the cubic itself.
      double a = lo, b = end, s = lo + (end - lo) * (gc(lo) / (gc(lo) - gc(end)));
      for (int it = 0; it < 8; ++it) {
        const double v = gc(s);
        if (v > 0.0) a = s; else b = s;
        const double d = g[1] + s * (2.0 * g[2] + 3.0 * s * g[3]);
        double next = d != 0.0 ? s - v / d : 0.5 * (a + b);
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        if (std::abs(next - s) <= 1e-15 * h) break;
        s = next;
      }
      guess = s, slope = g[1] + s * (2.0 * g[2] + 3.0 * s * g[3]);
    }
    hi = locate_crossing(f, lo, end, f0, fh, 4e-16 * h, guess, slope, 200, switch_noise(mask, i, k, trial));
    if (!(hi >= 0.0)) throw NumericalError("an event could not be located within its step", t);
  } else if (fh >= 0.0) {
    return -1.0;  // violated only within rounding of the bracket: not an event
  }
  return hi;
}

void Engine::located_step(std::uint32_t& mask, Kinematics& k, double& t, long n, long nsteps, RunResult& out) {
  const double dt = s_.dt_s;
  const double t_next = n + 1 == nsteps ? duration_ : static_cast<double>(n + 1) * dt;
  const int nsw = static_cast<int>(low_.switches.size());
  Kinematics trial, located, probe, at_first;
  impacts_this_step_ = 0;
  int events = 0;
  bool nominal = n + 1 < nsteps;  // a whole step of length dt: cached factorization
  while (true) {
    const double h = nominal ? dt : t_next - t;
    step(mask, k, t, h, trial, nominal);
    int first = -1;
    double tau_first = h;
    bool have_first = false;  // at_first holds the step to tau_first (its last probe)
    for (int i = 0; i < nsw; ++i) {
      double probed = -1.0;
      const double hi = locate_switch(mask, i, k, trial, t, h, probe, probed);
      if (hi < 0.0) continue;
      if (first < 0 || hi < tau_first) {
        first = i, tau_first = hi;
        have_first = probed == hi;
        if (have_first) std::swap(at_first, probe);
      }
    }
    if (first < 0) {
      accumulate(mask, k, trial, t, h);
      interior_peak(mask, k, trial, t, h, out);
      if (track_all_) note_interior(mask, k, trial, t, h);
      k = trial;
      t = t_next;
      note_step_end(k, t, mask, out);
      return;
    }
    if (!s_.locate_events) tau_first = h;
    if (tau_first > 0.0) {
      // The located point is where the search's last probe stepped to (the same step,
      // not taken again), unless it is a whole step (the nominal step's own factors).
      if (have_first && s_.locate_events && tau_first != dt) std::swap(located, at_first);
      else step(mask, k, t, tau_first, located, tau_first == dt);
      accumulate(mask, k, located, t, tau_first);
      interior_peak(mask, k, located, t, tau_first, out);
      if (track_all_) note_interior(mask, k, located, t, tau_first);
      k = located;
      t = tau_first == h ? t_next : t + tau_first;
      ++out.substeps;
      note_step_end(k, t, mask, out);
    }
    apply_switch(mask, first, k, t, out);
    equilibrium(mask, k, t);
    note_step_end(k, t, mask, out);
    nominal = false;
    if (++events > kMaxEventsPerStep)
      throw NumericalError("more than " + std::to_string(kMaxEventsPerStep) +
                               " contact events in one step; the step cannot be completed",
                           t);
    if (t >= t_next) return;
  }
}

void Engine::finish(std::uint32_t mask, const Kinematics& k, RunResult& out) {
  out.energy = energy_;
  out.energy.kinetic_J = kinetic(k.v);
  out.energy.strain_J = strain(mask, k.x);
  out.final_deck_energy_J = deck_energy(k);
  out.plastic_offsets_m.assign(m_.plastic_springs.size(), 0.0);
  out.gap_sets_m.assign(m_.gaps.size(), 0.0);
  for (std::size_t e = 0; e < low_.elements.size(); ++e) {  // (the types with a moving offset)
    const LoweredElement& el = low_.elements[e];
    if (el.slot < 0) continue;
    const double kept = offsets_[static_cast<std::size_t>(el.slot)];
    const double o = el.offset_now ? el.offset_now(*this, static_cast<int>(e), mask, k) : kept;
    if (el.label >= 0) out.plastic_work_J[static_cast<std::size_t>(el.label)] += el.plastic_force_N * std::abs(o - kept);
    (el.rank == 0 ? out.gap_sets_m : out.plastic_offsets_m)[static_cast<std::size_t>(el.index)] = o;
  }
  for (std::size_t e = 0; e < low_.elements.size(); ++e)
    if (low_.elements[e].end) low_.elements[e].end(*this, static_cast<int>(e), mask, k, out);
  if (track_all_) {
    for (int i = 0; i < n_; ++i) {
      const bool deck = i == m_.deck;
      out.x_max_m.push_back(deck ? out.deck_max_x_m : x_range_[i].max);
      out.x_min_m.push_back(deck ? out.deck_min_x_m : x_range_[i].min);
      out.v_max_m_s.push_back(v_range_[i].max), out.v_min_m_s.push_back(v_range_[i].min);
    }
    out.gap_rate_max_m_s = gap_rate_;
    for (const Range& u : pair_range_) out.pair_max_m.push_back(u.max), out.pair_min_m.push_back(u.min);
  }
  const double scale = std::max(out.max_abs_input_J, energy_.initial_J);
  out.balance_error_rel = scale > 0.0 ? max_residual_ / scale : 0.0;
}

RunResult Engine::run() {
  RunResult out;
  out.history.dof = n_;
  out.engagements.assign(m_.labels.size(), 0);
  out.plastic_work_J.assign(m_.labels.size(), 0.0);
  const long nsteps = step_count(duration_, s_.dt_s);
  out.duration_s = duration_;
  out.steps = nsteps;
  Kinematics k;
  std::uint32_t mask = start_state(k, out);
  double t = 0.0;
  // (The kernels keep no pair's extremes: a model that tracks pairs takes the general step.)
  const bool kernels = s_.locate_events && s_.recurrence_kernel && pair_range_.empty();
  for (long n = 0; n < nsteps; ++n) {
    // Whole steps clear of every event by the state's recurrence; the general step below
    // takes the step it stops at (an event, a close call, or the last step).
    if (kernels && n + 1 < nsteps) n = kernel_stretch(mask, k, t, n, nsteps, out);
    if ((n & 255) == 0) core::check_stop();
    located_step(mask, k, t, n, nsteps, out);
    if (s_.record_history && ((n + 1) % s_.output_stride == 0 || n + 1 == nsteps)) record(k, t, out);
    if (s_.event_sink && out.events.size() >= kEventBlock) stream_events(out);
  }
  finish(mask, k, out);
  if (s_.event_sink) stream_events(out);
  return out;
}

}  // namespace bridgepound::integrate::detail
