// Dormand-Prince 5(4) with dense output and located branch switches, for model 2 with
// contact elements. The method and its accuracy control: simulate_contact.hpp and
// docs/theory.md section 14.

#include "bridgepound/contact/simulate_contact.hpp"

#include <boost/math/tools/toms748_solve.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "bridgepound/core/error.hpp"
#include "../integrate/detail/elements.hpp"
#include "../integrate/detail/extremes.hpp"
#include "../integrate/detail/history.hpp"

#include "contact_integrator.hpp"

namespace bridgepound::contact::detail {

void Integrator::record(ContactResult& out) {
  integrate::detail::append_row(out.run.history, t_, y_.data(), y_.data() + n_, n_, deck_energy(y_), energy(y_));
}

void Integrator::book_step(double h, const State& y0, const State& y1, ContactResult& out) {
  // Peaks of the deck: the step end and interior zeros of its velocity on the dense output.
  const int vd = n_ + deck_;
  constexpr int kSamples = 8;
  double prev = y0[vd], th_prev = 0.0;
  for (int s = 1; s <= kSamples; ++s) {
    const double th = static_cast<double>(s) / kSamples;
    const double v = s == kSamples ? y1[vd] : dense(vd, th);
    if ((prev > 0.0 && v < 0.0) || (prev < 0.0 && v > 0.0)) {
      std::uintmax_t iters = 100;
      const auto r = boost::math::tools::toms748_solve(
          [&](double q) { return dense(vd, q); }, th_prev, th, prev, v,
          [](double a, double b) { return std::abs(b - a) <= 1e-15; }, iters);
      const double tr = 0.5 * (r.first + r.second);
      track_peak(t_ + tr * h, dense(deck_, tr));
    }
    prev = v, th_prev = th;
  }
  t_ += h;  // the caller may set t_ exactly afterwards
  y_ = y1;
  for (int i = 0; i < N_; ++i)
    if (!std::isfinite(y_[i])) throw NumericalError("the contact integration produced a non-finite state", t_);
  track_peak(t_, y_[deck_]);
  for (int p = 0; p < np_; ++p) {
    if (phase_[p] == Phase::kOpen) continue;
    auto& ep = out.episodes[static_cast<std::size_t>(open_episode_[p])];
    const double d = delta(p, y_);
    ep.max_penetration_m = std::max(ep.max_penetration_m, d);
    ep.peak_force_N =
        std::max(ep.peak_force_N, contact_force(cm_.elements[p], phase_[p], d, delta_dot(p, y_), v0_[p]).total_N);
  }
  const Energy e = energy(y_);
  run_->max_abs_input_J = std::max(run_->max_abs_input_J, std::abs(e.input_J));
  max_residual_ = std::max(max_residual_, std::abs(e.residual_J()));
}

void Integrator::end_episode(int p, bool complete, ContactResult& out) {
  auto& ep = out.episodes[static_cast<std::size_t>(open_episode_[p])];
  const auto& el = cm_.elements[p];
  ep.complete = complete;
  ep.t_end_s = t_;
  ep.separation_speed_m_s = -delta_dot(p, y_);
  ep.restitution = ep.closing_speed_m_s > 0.0 ? ep.separation_speed_m_s / ep.closing_speed_m_s : 0.0;
  ep.a_v_after_m_s = y_[n_ + el.a];
  ep.b_v_after_m_s = y_[n_ + el.b];
  ep.dissipated_J = y_[iE_d(p)] - ep.dissipated_J;  // held the value at the start
  const double vb = el.a == deck_ ? ep.a_v_before_m_s : ep.b_v_before_m_s;
  const double va = el.a == deck_ ? ep.a_v_after_m_s : ep.b_v_after_m_s;
  ep.deck_loss_J = (el.a == deck_ || el.b == deck_) ? 0.5 * mass_[deck_] * (vb * vb - va * va) : 0.0;
  deck_loss_ += ep.deck_loss_J;
  Event ev;
  ev.t_s = ep.t_begin_s;
  ev.side = ep.side;
  ev.kind = EventKind::kImpact;
  ev.closing_speed_m_s = ep.closing_speed_m_s;
  const bool a_is_deck = el.a == deck_;
  ev.deck_v_before_m_s = a_is_deck ? ep.a_v_before_m_s : ep.b_v_before_m_s;
  ev.abut_v_before_m_s = a_is_deck ? ep.b_v_before_m_s : ep.a_v_before_m_s;
  ev.deck_v_after_m_s = a_is_deck ? ep.a_v_after_m_s : ep.b_v_after_m_s;
  ev.abut_v_after_m_s = a_is_deck ? ep.b_v_after_m_s : ep.a_v_after_m_s;
  ev.dissipated_J = ep.dissipated_J;
  ev.deck_loss_J = ep.deck_loss_J;
  out.run.events.push_back(ev);
}

void Integrator::switch_branch(const Fn& f, ContactResult& out) {
  ++out.events;
  ++out.run.substeps;
  if (f.kind == FnKind::kSoil) {
    set_soil(soil_ ^ (1u << f.index));
    return;
  }
  const int p = f.index;
  const auto& el = cm_.elements[p];
  if (f.kind == FnKind::kPairAux) {
    if (el.law == ContactLaw::kJankowski) phase_[p] = phase_[p] == Phase::kLoaded ? Phase::kRestitution : Phase::kLoaded;
    else phase_[p] = phase_[p] == Phase::kLoaded ? Phase::kClipped : Phase::kLoaded;
    return;
  }
  if (phase_[p] != Phase::kOpen) {  // the contact ends
    end_episode(p, true, out);
    phase_[p] = Phase::kOpen;
    return;
  }
  // The contact begins.
  const double dd = delta_dot(p, y_);
  v0_[p] = std::max(dd, s_.hertzdamp_min_v0_m_s);
  if ((el.law == ContactLaw::kHertzdamp || el.law == ContactLaw::kHertzdampMd2006) && dd < s_.hertzdamp_min_v0_m_s)
    ++out.slow_starts;
  phase_[p] = Phase::kLoaded;
  if (el.law == ContactLaw::kJankowski && dd <= 0.0) phase_[p] = Phase::kRestitution;
  if (el.can_clip() && aux_raw(p, y_) < 0.0) phase_[p] = Phase::kClipped;
  Episode ep;
  ep.pair = p;
  ep.side = el.side;
  ep.t_begin_s = t_;
  ep.closing_speed_m_s = dd;
  ep.a_v_before_m_s = y_[n_ + el.a];
  ep.b_v_before_m_s = y_[n_ + el.b];
  ep.dissipated_J = y_[iE_d(p)];
  open_episode_[p] = static_cast<int>(out.episodes.size());
  out.episodes.push_back(ep);
  if (el.side == model::Side::kLeft) ++out.run.impacts_left;
  else ++out.run.impacts_right;
}

/// The times every step ends at: the record's samples and the output grid, merged (and T),
/// with the output step number at each (-1 where none).
struct Breaks {
  std::vector<double> t;
  std::vector<long> out_index;
  long nout = 0;
};

Breaks step_breaks(double T, double dt_out, double dt_rec) {
  if (!(T > 0.0) || !(dt_out > 0.0))
    throw InputError({"", 0, T > 0.0 ? "output_dt" : "motion.duration", fmt::format("{} s", T > 0.0 ? dt_out : T),
                      "a motion of some duration and an output step > 0"});
  Breaks b;
  b.nout = integrate::step_count(T, dt_out);
  const long nout = b.nout;
  const long nrec = static_cast<long>(std::ceil(T / dt_rec - 1e-9));
  if (nout > 50'000'000 || nrec > 50'000'000)
    throw InputError({"", 0, nout > nrec ? "output_dt" : "motion.dt", fmt::format("{} steps", std::max(nout, nrec)),
                      "at most 50,000,000 output steps and record samples in one contact analysis"});
  b.t.reserve(static_cast<std::size_t>(nout + nrec + 1));
  b.out_index.reserve(b.t.capacity());
  long io = 1, ir = 1;
  const double eps = 1e-9 * std::min(dt_out, dt_rec);
  while (true) {
    const double to = io < nout ? static_cast<double>(io) * dt_out : T;
    const double tr = ir < nrec ? static_cast<double>(ir) * dt_rec : T;
    if (to >= T - eps && tr >= T - eps) break;
    if (std::abs(to - tr) <= eps) {
      b.t.push_back(to), b.out_index.push_back(io), ++io, ++ir;
    } else if (to < tr) {
      b.t.push_back(to), b.out_index.push_back(io), ++io;
    } else {
      b.t.push_back(tr), b.out_index.push_back(-1), ++ir;
    }
  }
  b.t.push_back(T);
  b.out_index.push_back(nout);
  return b;
}

void Integrator::start(ContactResult& out, long nout) {
  auto& r = out.run;
  for (int i = 0; i < n_; ++i) {
    y_[i] = m_.initial_x_m.at(static_cast<std::size_t>(i));
    y_[n_ + i] = m_.initial_v_m_s.at(static_cast<std::size_t>(i));
  }
  std::uint32_t soil = 0;
  for (std::size_t b = 0; b < links_.switches.size(); ++b) {
    const int i = links_.switches[b].form[0].a;
    if (y_[i] < 0.0 || (y_[i] == 0.0 && y_[n_ + i] < 0.0)) soil |= 1u << b;
  }
  set_soil(soil);
  for (int i = 2 * n_; i < N_; ++i) y_[i] = 0.0;
  for (int p = 0; p < np_; ++p) {
    phase_[p] = Phase::kOpen;
    if (delta(p, y_) > 0.0) model::throw_initial_overlap("", cm_.elements[p].side, -delta(p, y_));
  }
  e0_ = kinetic(y_) + strain(y_);
  r.energy.initial_J = e0_;
  if (s_.record_history) {
    const std::size_t rows = static_cast<std::size_t>(nout / s_.output_stride + 2);
    r.history.dof = n_;
    r.history.t_s.reserve(rows);
    r.history.x_m.reserve(rows * static_cast<std::size_t>(n_));
    r.history.v_m_s.reserve(rows * static_cast<std::size_t>(n_));
    r.history.deck_energy_J.reserve(rows);
    r.history.energy.reserve(rows);
    record(out);
  }
  r.history.dof = n_;
  track_peak(0.0, y_[deck_]);
}

void Integrator::advance_to(double tb, double T, double& h, long& same_time_events, ContactResult& out) {
  const double h_min = 1e-14 * std::max(1.0, T);
  State y1;
  while (t_ < tb) {
    if (out.accepted_steps + out.rejected_steps > s_.max_steps)
      throw NumericalError("more than " + std::to_string(s_.max_steps) + " Runge-Kutta steps", t_);
    bool to_break = false;
    if (t_ + h * (1.0 + 1e-9) >= tb) h = tb - t_, to_break = true;
    const double err = step(t_, h, y_, y1);
    if (!(err <= 1.0)) {
      ++out.rejected_steps;
      const double fac = std::isfinite(err) ? std::max(0.2, 0.9 * std::pow(err, -0.2)) : 0.2;
      h *= std::min(fac, 0.9);
      if (h < h_min) throw NumericalError("the step size fell below " + std::to_string(h_min) + " s", t_);
      continue;
    }
    const double h_next = h * std::min(5.0, std::max(0.2, 0.9 * std::pow(std::max(err, 1e-10), -0.2)));
    prepare_dense(h, y_, y1);
    double theta = 1.0;
    Fn which{FnKind::kPairDelta, 0};
    const State y0 = y_;
    if (locate(y0, theta, which)) {
      ++out.accepted_steps;
      if (theta < 1.0 - 1e-14) {
        const double he = theta * h;
        if (he > 0.0) {
          step(t_, he, y0, y1);  // retaken to exactly the switch
          prepare_dense(he, y0, y1);
          book_step(he, y0, y1, out);
          same_time_events = 0;
        } else if (++same_time_events > 1000) {
          throw NumericalError("more than 1000 contact switches at one instant", t_);
        }
      } else {
        book_step(h, y0, y1, out);
        if (to_break) t_ = tb;
        same_time_events = 0;
      }
      switch_branch(which, out);
      rhs(t_, y_, k_[0]);  // the branch changed: no FSAL
      const Energy e = energy(y_);
      max_residual_ = std::max(max_residual_, std::abs(e.residual_J()));
      h = std::max(h_next * 0.5, 1e-9 * std::max(1.0, T));
      h = std::min(h, h_next);
      continue;
    }
    ++out.accepted_steps;
    book_step(h, y0, y1, out);
    if (to_break) t_ = tb;
    k_[0] = k_[6];
    h = h_next;
  }
}

void Integrator::finish(ContactResult& out, double T) {
  auto& r = out.run;
  // Episodes still open at the end: booked with the final velocities, marked incomplete.
  for (int p = 0; p < np_; ++p)
    if (phase_[p] != Phase::kOpen) end_episode(p, false, out);
  std::stable_sort(r.events.begin(), r.events.end(), [](const Event& a, const Event& b) { return a.t_s < b.t_s; });
  r.energy = energy(y_);
  if (s_.record_history && !r.history.energy.empty()) r.history.energy.back().deck_impact_loss_J = deck_loss_;
  r.duration_s = T;
  r.steps = out.accepted_steps;
  r.final_deck_energy_J = deck_energy(y_);
  const double scale = std::max(r.max_abs_input_J, e0_);
  r.balance_error_rel = scale > 0.0 ? max_residual_ / scale : 0.0;
  r.substeps_per_step = 1;
}

ContactResult Integrator::run() {
  ContactResult out;
  run_ = &out.run;
  const double T = motion_.analysis_end_s();
  const double dt_out = s_.output_dt_s > 0.0 ? s_.output_dt_s : motion_.dt_s;
  const Breaks breaks = step_breaks(T, dt_out, motion_.dt_s);
  start(out, breaks.nout);
  rhs(t_, y_, k_[0]);
  double h = std::min(1e-3, breaks.t.front());
  long same_time_events = 0;
  for (std::size_t ib = 0; ib < breaks.t.size(); ++ib) {
    advance_to(breaks.t[ib], T, h, same_time_events, out);
    const long io = breaks.out_index[ib];
    if (s_.record_history && io > 0 && (io % s_.output_stride == 0 || io == breaks.nout)) record(out);
  }
  finish(out, T);
  return out;
}

}  // namespace bridgepound::contact::detail

namespace bridgepound::contact {

ContactResult simulate_contact(const ContactModel& model, const motion::GroundMotion& motion,
                               const ContactSettings& settings) {
  detail::Integrator integ(model, motion, settings);
  return integ.run();
}

}  // namespace bridgepound::contact
