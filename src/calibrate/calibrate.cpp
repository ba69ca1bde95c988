#include "bridgepound/calibrate/calibrate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <utility>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/interrupt.hpp"
#include "bridgepound/core/limits.hpp"
#include "../core/parallel.hpp"

namespace bridgepound::calibrate {

double damping_unit(const model::BridgeSpec& b) {
  const double m = b.frames.empty() ? b.deck_mass_kg : b.frames.back().mass_kg;
  return 2.0 * std::sqrt(b.right.stiffness_N_per_m * m);
}

Ratios damping_ratios(const model::BridgeSpec& b, double c) {
  if (!b.frames.empty()) {  // one ratio shared by every gap; the pier bases do not apply
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {c / damping_unit(b), nan, nan};
  }
  const double m = b.deck_mass_kg, kr = b.right.stiffness_N_per_m, kp = b.pier_stiffness_N_per_m;
  auto z = [&](double k) { return k > 0 ? c / (2.0 * std::sqrt(k * m)) : 0.0; };
  return {z(kr), z(kp), z(kp + kr)};
}

namespace {

/// The bridge with model 3's damper set to c on both sides; a bridge of frames: every gap's
/// to the one ratio zeta = c / damping_unit, each gap's c = zeta 2 sqrt(k m) of its own.
model::BridgeSpec with_damper(const model::BridgeSpec& b, double c) {
  model::BridgeSpec out = b;
  if (!b.frames.empty()) {
    const double zeta = c / damping_unit(b);
    for (auto* side : {&out.left, &out.right}) side->equivalent_damping_N_s_per_m.reset(), side->equivalent_damping_ratio = zeta;
    for (auto& h : out.hinges) h.equivalent_damping_N_s_per_m.reset(), h.equivalent_damping_ratio = zeta;
    return out;
  }
  for (auto* side : {&out.left, &out.right}) {
    side->equivalent_damping_ratio.reset();
    side->equivalent_damping_N_s_per_m = c;
  }
  return out;
}

}  // namespace

std::vector<double> find_roots(const std::function<double(double)>& f, std::vector<double>& s,
                               std::vector<double>& fs, double accept) {
  // Every evaluation kept: TOMS 748's bracket ends and Brent's points are runs already made.
  std::vector<std::pair<double, double>> seen;
  double last = 0.0;
  auto g = [&](double x) {
    for (const auto& [xs, fx] : seen)
      if (xs == x) return last = fx;
    const double fx = f(x);
    seen.emplace_back(x, fx);
    return last = fx;
  };
  // Pairs hidden around an extremum the scan sees on the wrong side of zero.
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    const bool max_below = fs[i] < 0.0 && fs[i] > fs[i - 1] && fs[i] >= fs[i + 1];
    const bool min_above = fs[i] > 0.0 && fs[i] < fs[i - 1] && fs[i] <= fs[i + 1];
    if (!max_below && !min_above) continue;
    const double sign = max_below ? -1.0 : 1.0;  // Brent minimizes sign * f
    std::uintmax_t iters = 30;
    const auto m = boost::math::tools::brent_find_minima([&](double x) { return sign * g(x); }, s[i - 1], s[i + 1],
                                                         24, iters);
    const double fm = g(m.first);
    if ((fm < 0.0) == (fs[i] < 0.0) && fm != 0.0) continue;
    const std::size_t at = m.first < s[i] ? i : i + 1;
    s.insert(s.begin() + static_cast<long>(at), m.first);
    fs.insert(fs.begin() + static_cast<long>(at), fm);
    ++i;  // past the inserted point
  }
  std::vector<double> roots;
  const std::size_t n = s.size();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (fs[i] == 0.0) {
      roots.push_back(s[i]);
      continue;
    }
    if ((fs[i] < 0.0) == (fs[i + 1] < 0.0) || fs[i + 1] == 0.0) continue;
    std::uintmax_t iters = 100;
    const double enough = accept / 100.0;
    const auto tol = [&](double a, double b) {
      return std::abs(b - a) <= 1e-14 * std::max(std::abs(a), std::abs(b)) || std::abs(last) <= enough;
    };
    seen.emplace_back(s[i], fs[i]), seen.emplace_back(s[i + 1], fs[i + 1]);
    last = std::numeric_limits<double>::infinity();  // no evaluation of this bracket yet
    const auto br = boost::math::tools::toms748_solve(g, s[i], s[i + 1], fs[i], fs[i + 1], tol, iters);
    const double fa = g(br.first), fb = g(br.second);
    // A sign change across a jump of f (a closing gained or lost) is not a root.
    if (std::min(std::abs(fa), std::abs(fb)) <= accept)
      roots.push_back(std::abs(fa) <= std::abs(fb) ? br.first : br.second);
  }
  if (fs[n - 1] == 0.0) roots.push_back(s[n - 1]);
  std::sort(roots.begin(), roots.end());
  return roots;
}

namespace {

void check_settings(const Settings& s) {
  // (The command line and the Python module check these first, naming their own options.)
  if (!(s.zeta_min >= 1e-12 && s.zeta_max > s.zeta_min && s.zeta_max <= 1e6))
    throw InputError({"calibrate", 0, "zeta_min/zeta_max", fmt::format("{} .. {}", s.zeta_min, s.zeta_max),
                      "expected 1e-12 <= zeta_min < zeta_max <= 1e6"});
  if (s.scan_points < 3 || s.scan_points > limits::kScanPoints)
    throw InputError({"calibrate", 0, "scan_points", std::to_string(s.scan_points),
                      fmt::format("expected 3 to {} points", limits::kScanPoints)});
  if (s.jobs < 0 || s.jobs > limits::kJobs)
    throw InputError({"calibrate", 0, "jobs", std::to_string(s.jobs), fmt::format("expected 0 to {}", limits::kJobs)});
}

/// The slope dL3/dc at the root, whether L3 is smooth there, and what a 1 % larger target
/// would ask of c_eq (NaN where unreached).
template <class Loss>
void certainty(Result& r, double target, Loss&& loss) {
  if (r.reached && r.c_eq_N_s_per_m > 0.0) {
    constexpr double kStep = 1e-3;
    const double c = r.c_eq_N_s_per_m, up = c * std::exp(kStep), down = c * std::exp(-kStep);
    // (L3(c_eq) is the target to within the acceptance, 1e-9 of it: no run needed there.)
    const double l_up = loss(up), l_down = loss(down), l_mid = target;
    const double right = (l_up - l_mid) / (up - c), left = (l_mid - l_down) / (c - down);
    r.certainty.slope_J_per_N_s_m = (l_up - l_down) / (up - down);
    r.certainty.smooth = std::abs(right - left) <= 0.5 * std::max(std::abs(right), std::abs(left));
    r.certainty.c_change_per_percent_target = 0.01 * target / (c * r.certainty.slope_J_per_N_s_m);
  } else if (!r.reached) {
    r.certainty.slope_J_per_N_s_m = r.certainty.c_change_per_percent_target = std::nan("");
  }
}

/// Not exact: the same calibration at half the step says whether c_eq has converged (into
/// r.step_check); returns its model-3 runs.
int check_half_step(const model::BridgeSpec& bridge, const motion::GroundMotion& record, const Settings& s,
                    double dt_s, Result& r) {
  model::BridgeSpec fine = bridge;
  fine.analysis.dt_s = dt_s / 2.0;
  Settings once = s;
  once.step_check = false;
  const Result f = calibrate(fine, record, once);
  auto& k = r.step_check;
  k.done = true;
  k.dt_s = fine.analysis.dt_s;
  k.c_eq_N_s_per_m = f.c_eq_N_s_per_m;
  k.reached = f.reached;
  k.change_rel = r.c_eq_N_s_per_m > 0.0 ? std::abs(f.c_eq_N_s_per_m - r.c_eq_N_s_per_m) / r.c_eq_N_s_per_m
                                       : (f.c_eq_N_s_per_m > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
  k.converged = k.change_rel <= kStepCheckTolerance && f.reached == r.reached;
  return f.model3_runs;
}

}  // namespace

Result calibrate(const model::BridgeSpec& bridge, const motion::GroundMotion& record, const Settings& s) {
  check_settings(s);
  Result r;
  auto run_model2 = [&] { r.model2 = run::analyze(bridge, model::ModelKind::kClassicalImpact, record, true); };
  if (!(bridge.right.stiffness_N_per_m > 0.0)) {
    run_model2();  // its errors first
    throw InputError({bridge.file, 0, "abutments.right.stiffness", "0",
                      "the calibration's range is set in damping ratios of the deck on the abutment "
                      "spring; expected an abutment stiffness > 0"});
  }
  const double c_unit = damping_unit(bridge);
  r.c_min_N_s_per_m = s.zeta_min * c_unit;
  r.c_max_N_s_per_m = s.zeta_max * c_unit;

  // Every model-3 run differs only in the dampers' coefficient: the model, the prepared
  // motion (prepared as the model-2 run prepares it) and the solver settings are made once
  // and the coefficient set in a copy.
  // (A bridge of frames: each gap's damper at c = c_unit, zeta 1, scaled by c / c_unit: one
  // shared ratio; its restrainers have none.)
  const bool frames = !bridge.frames.empty();
  const model::Model base = model::build_model(with_damper(bridge, frames ? c_unit : 0.0), model::ModelKind::kEquivalentDamper);
  motion::GroundMotion motion;
  try {
    motion = motion::prepare(record, bridge.motion_scale, bridge.motion_duration_s, bridge.motion_pad_s);
  } catch (const InputError& e) {
    throw run::with_origin(bridge, e);
  }
  integrate::SolverSettings settings = run::solver_settings(bridge, motion);
  settings.record_history = false;
  const std::vector<double> grid = integrate::sample_record(motion, settings.dt_s);  // for every run
  settings.sampled_ag = grid;
  settings.sampled_dt_s = settings.dt_s;
  // The runs differ only in their dampers, idle until a gap first closes: that stretch is
  // made once per step grid.
  integrate::SharedStart start;
  settings.shared_start = &start;
  std::atomic<int> runs{0};
  auto damper_loss = [&](double c) {
    model::Model m = base;
    for (auto& g : m.gaps) g.damping_N_s_per_m = frames ? g.damping_N_s_per_m * (c / c_unit) : c;
    return integrate::simulate(m, motion, settings).energy.equivalent_damper_J;
  };
  auto loss = [&](double c) {
    ++runs;
    return damper_loss(c);
  };

  // The model-2 run (the target) and the scan's points are independent: on more than one
  // thread they are spread over the threads asked for, model 2 first and then the stiffest
  // dampers (sub-stepped, so they cost the most; taking them early leaves the cheap ones to
  // even out the threads at the end), the scan used, its runs counted and its errors
  // reported only where the target asks for a damper. On one thread the scan waits for
  // the target and is not run where none is needed.
  const double s0 = std::log(r.c_min_N_s_per_m), s1 = std::log(r.c_max_N_s_per_m);
  const int n = std::max(3, s.scan_points);
  std::vector<double> sv(n), fv(n), l3(n);
  std::vector<std::exception_ptr> scan_failed(n);
  for (int i = 0; i < n; ++i) sv[i] = s0 + (s1 - s0) * i / (n - 1);
  auto scan_point = [&](int i) {
    try {
      l3[i] = damper_loss(std::exp(sv[i]));
    } catch (...) {
      scan_failed[i] = std::current_exception();
    }
  };
  const int threads = core::thread_count(s.jobs, static_cast<std::size_t>(n) + 1);
  if (threads > 1) {
    core::for_each_index(static_cast<std::size_t>(n) + 1, threads, [&](std::size_t j, int) {
      if (j == 0) {
        run_model2();
      } else {
        scan_point(n - static_cast<int>(j));
      }
    });
  } else {
    run_model2();
    if (r.model2.result.energy.deck_impact_loss_J > 0.0)
      for (int i = n - 1; i >= 0; --i) scan_point(i);
  }
  const double target = r.model2.result.energy.deck_impact_loss_J;
  r.target_deck_loss_J = target;

  if (target <= 0.0) {
    // No impact took energy from the deck: no damper is needed.
    r.reached = true;
    r.roots = {0.0};
    r.c_eq_N_s_per_m = 0.0;
  } else {
    for (int i = n - 1; i >= 0; --i)
      if (scan_failed[i]) std::rethrow_exception(scan_failed[i]);  // the stiffest failing damper
    runs += n;
    for (int i = 0; i < n; ++i) {
      r.scan.push_back({std::exp(sv[i]), l3[i]});
      fv[i] = l3[i] - target;
    }
    auto f = [&](double sl) { return loss(std::exp(sl)) - target; };
    for (const double root : find_roots(f, sv, fv, s.loss_rel_tol * target)) r.roots.push_back(std::exp(root));
    if (!r.roots.empty()) {
      r.reached = true;
      r.c_eq_N_s_per_m = r.roots.front();
    } else {
      // Unreached: the closest L3 to the target, refined around the best scan point.
      const int size = static_cast<int>(sv.size());
      int best = 0;
      for (int i = 1; i < size; ++i)
        if (std::abs(fv[i]) < std::abs(fv[best])) best = i;
      const double lo = sv[std::max(0, best - 1)], hi = sv[std::min(size - 1, best + 1)];
      const auto m = boost::math::tools::brent_find_minima([&](double sl) { return std::abs(f(sl)); }, lo, hi, 40);
      r.c_eq_N_s_per_m = std::abs(m.second) < std::abs(fv[best]) ? std::exp(m.first) : std::exp(sv[best]);
    }
  }
  certainty(r, target, loss);
  const int check_runs = s.step_check && bridge.analysis.integrator != model::IntegratorKind::kExact
                             ? check_half_step(bridge, record, s, settings.dt_s, r)
                             : 0;
  r.model3 = run::analyze(with_damper(bridge, r.c_eq_N_s_per_m), model::ModelKind::kEquivalentDamper, record, true);
  r.model3_runs = runs + 1 + check_runs;
  r.achieved_deck_loss_J = r.model3.result.energy.equivalent_damper_J;
  const Ratios z = damping_ratios(bridge, r.c_eq_N_s_per_m);
  r.zeta_deck_on_abutment = z.deck_on_abutment;
  r.zeta_deck_on_pier = z.deck_on_pier;
  r.zeta_deck_on_pier_and_abutment = z.deck_on_pier_and_abutment;
  r.agreement = run::agreement(r.model2.result, r.model2.model.deck, r.model3.result, r.model3.model.deck);
  return r;
}

}  // namespace bridgepound::calibrate
