// The recurrence kernel (docs/theory.md §5b) against the general step it stands in for:
// every model with every integrator, on a record, with and without the kernel.

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
using bp::model::IntegratorKind;
using bp::model::ModelKind;

struct Case {
  const char* name;
  ModelKind model;
  IntegratorKind integrator;
  double restitution;
  /// Model 3's. 6e7 makes its closed state sub-stepped (h <= m/c / 10); the kernel then
  /// takes whole steps in the open state where the general path takes sub-steps
  /// throughout, which only the exact integrator does not notice: that case is exact only.
  double damper_N_s_per_m;
};

bp::integrate::RunResult run_case(const Case& c, const bp::motion::GroundMotion& g, bool kernel) {
  auto b = example_bridge();
  for (auto* side : {&b.left, &b.right}) {
    side->restitution = c.restitution;
    side->equivalent_damping_N_s_per_m = c.damper_N_s_per_m;
  }
  bp::integrate::SolverSettings s;
  s.integrator = c.integrator;
  s.dt_s = 0.005;
  s.record_history = true;
  s.recurrence_kernel = kernel;
  return bp::integrate::simulate(bp::model::build_model(b, c.model), g, s);
}

class Kernel : public ::testing::TestWithParam<Case> {};

TEST_P(Kernel, AgreesWithTheGeneralStepToRounding) {
  const auto g = record_10s();
  const auto fast = run_case(GetParam(), g, true);
  const auto slow = run_case(GetParam(), g, false);
  // The same events at the same times, the same extremes, ledger and history, to a
  // rounding-level tolerance (the kernel sums the same terms in another order).
  ASSERT_GT(fast.closures_left + fast.closures_right + fast.impacts_left + fast.impacts_right, 0)
      << "the case must exercise contact";
  EXPECT_EQ(fast.closures_left, slow.closures_left);
  EXPECT_EQ(fast.closures_right, slow.closures_right);
  EXPECT_EQ(fast.impacts_left, slow.impacts_left);
  EXPECT_EQ(fast.impacts_right, slow.impacts_right);
  ASSERT_EQ(fast.events.size(), slow.events.size());
  // An event's time is as well defined as its switching function's slope allows: an impact
  // moves by the state's rounding over its closing speed, so a touch at zero closing speed
  // (the end of a plastic chatter) is not defined in time at all (seen: 5e-8 s).
  double tol_t = 1e-9;
  for (std::size_t i = 0; i < fast.events.size(); ++i) {
    const auto& ev = slow.events[i];
    if (ev.kind == bp::integrate::EventKind::kImpact)
      tol_t = 1e-9 + 1e-13 * slow.deck_peak_abs_x_m / std::max(ev.closing_speed_m_s, 1e-300);
    EXPECT_EQ(fast.events[i].kind, ev.kind);
    EXPECT_NEAR(fast.events[i].t_s, ev.t_s, tol_t)
        << bp::integrate::event_kind_name(ev.kind) << ", closing at " << ev.closing_speed_m_s << " m/s";
  }
  const double x = slow.deck_peak_abs_x_m, tol_x = 1e-9 * x;
  EXPECT_NEAR(fast.deck_peak_abs_x_m, x, tol_x);
  EXPECT_NEAR(fast.deck_max_x_m, slow.deck_max_x_m, tol_x);
  EXPECT_NEAR(fast.deck_min_x_m, slow.deck_min_x_m, tol_x);
  EXPECT_NEAR(fast.deck_peak_time_s, slow.deck_peak_time_s, 1e-9);
  const double e = slow.max_abs_input_J, tol_e = 1e-9 * e;
  EXPECT_NEAR(fast.max_abs_input_J, e, tol_e);
  EXPECT_NEAR(fast.energy.input_J, slow.energy.input_J, tol_e);
  EXPECT_NEAR(fast.energy.damping_J, slow.energy.damping_J, tol_e);
  EXPECT_NEAR(fast.energy.equivalent_damper_J, slow.energy.equivalent_damper_J, tol_e);
  EXPECT_NEAR(fast.energy.impact_dissipated_J, slow.energy.impact_dissipated_J, tol_e);
  EXPECT_NEAR(fast.energy.kinetic_J + fast.energy.strain_J, slow.energy.kinetic_J + slow.energy.strain_J, tol_e);
  EXPECT_NEAR(fast.balance_error_rel, slow.balance_error_rel, 1e-10);
  ASSERT_EQ(fast.history.t_s.size(), slow.history.t_s.size());
  double dx = 0.0;
  for (std::size_t i = 0; i < fast.history.x_m.size(); ++i)
    dx = std::max(dx, std::abs(fast.history.x_m[i] - slow.history.x_m[i]));
  EXPECT_LE(dx, tol_x);
}

INSTANTIATE_TEST_SUITE_P(
    EveryModelAndIntegrator, Kernel,
    ::testing::Values(Case{"Model1Wilson", ModelKind::kGapSpring, IntegratorKind::kWilsonTheta, 0.6, 0.0},
                      Case{"Model1Newmark", ModelKind::kGapSpring, IntegratorKind::kNewmark, 0.6, 0.0},
                      Case{"Model1Hht", ModelKind::kGapSpring, IntegratorKind::kHht, 0.6, 0.0},
                      Case{"Model1Exact", ModelKind::kGapSpring, IntegratorKind::kExact, 0.6, 0.0},
                      Case{"Model2Wilson", ModelKind::kClassicalImpact, IntegratorKind::kWilsonTheta, 0.6, 0.0},
                      Case{"Model2Newmark", ModelKind::kClassicalImpact, IntegratorKind::kNewmark, 0.6, 0.0},
                      Case{"Model2Hht", ModelKind::kClassicalImpact, IntegratorKind::kHht, 0.6, 0.0},
                      Case{"Model2Exact", ModelKind::kClassicalImpact, IntegratorKind::kExact, 0.6, 0.0},
                      Case{"Model2PlasticWilson", ModelKind::kClassicalImpact, IntegratorKind::kWilsonTheta, 0.0, 0.0},
                      Case{"Model2PlasticExact", ModelKind::kClassicalImpact, IntegratorKind::kExact, 0.0, 0.0},
                      Case{"Model3Wilson", ModelKind::kEquivalentDamper, IntegratorKind::kWilsonTheta, 0.6, 3.4e6},
                      Case{"Model3Newmark", ModelKind::kEquivalentDamper, IntegratorKind::kNewmark, 0.6, 3.4e6},
                      Case{"Model3Hht", ModelKind::kEquivalentDamper, IntegratorKind::kHht, 0.6, 3.4e6},
                      Case{"Model3Exact", ModelKind::kEquivalentDamper, IntegratorKind::kExact, 0.6, 3.4e6},
                      Case{"Model3SubSteppedExact", ModelKind::kEquivalentDamper, IntegratorKind::kExact, 0.6, 6e7}),
    [](const auto& info) { return std::string(info.param.name); });

/// Every field of two analyses' results the same to the last bit, every history row too.
void expect_same_results(const bp::integrate::RunResult& a, const bp::integrate::RunResult& b) {
  EXPECT_EQ(a.history.t_s, b.history.t_s);
  EXPECT_EQ(a.history.x_m, b.history.x_m);
  EXPECT_EQ(a.history.v_m_s, b.history.v_m_s);
  EXPECT_EQ(a.history.deck_energy_J, b.history.deck_energy_J);
  ASSERT_EQ(a.history.energy.size(), b.history.energy.size());
  for (std::size_t i = 0; i < a.history.energy.size(); ++i) {
    EXPECT_EQ(a.history.energy[i].input_J, b.history.energy[i].input_J);
    EXPECT_EQ(a.history.energy[i].damping_J, b.history.energy[i].damping_J);
    EXPECT_EQ(a.history.energy[i].kinetic_J, b.history.energy[i].kinetic_J);
    EXPECT_EQ(a.history.energy[i].strain_J, b.history.energy[i].strain_J);
  }
  EXPECT_EQ(a.kernel_steps, b.kernel_steps);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].kind, b.events[i].kind);
    EXPECT_EQ(a.events[i].t_s, b.events[i].t_s);
    EXPECT_EQ(a.events[i].closing_speed_m_s, b.events[i].closing_speed_m_s);
  }
  EXPECT_EQ(a.deck_peak_abs_x_m, b.deck_peak_abs_x_m);
  EXPECT_EQ(a.deck_peak_time_s, b.deck_peak_time_s);
  EXPECT_EQ(a.deck_max_x_m, b.deck_max_x_m);
  EXPECT_EQ(a.deck_min_x_m, b.deck_min_x_m);
  EXPECT_EQ(a.max_abs_input_J, b.max_abs_input_J);
  EXPECT_EQ(a.balance_error_rel, b.balance_error_rel);
  EXPECT_EQ(a.energy.input_J, b.energy.input_J);
  EXPECT_EQ(a.energy.damping_J, b.energy.damping_J);
  EXPECT_EQ(a.energy.impact_dissipated_J, b.energy.impact_dissipated_J);
  EXPECT_EQ(a.energy.kinetic_J, b.energy.kinetic_J);
  EXPECT_EQ(a.energy.strain_J, b.energy.strain_J);
  EXPECT_EQ(a.final_deck_energy_J, b.final_deck_energy_J);
  EXPECT_EQ(a.energy.equivalent_damper_J, b.energy.equivalent_damper_J);
  EXPECT_EQ(a.wide_kernel_steps, b.wide_kernel_steps);
}

/// Model 2 between impacts runs on AVX lanes where the CPU has them (fast_run_lanes),
/// built for AVX-512 where the CPU has that: the same operations lane by lane as the kernel
/// that runs without AVX, so the same results to the last bit, every field and every
/// history row, with each build.
class WideVectors : public ::testing::TestWithParam<Case> {};

TEST_P(WideVectors, SameResultsToTheLastBit) {
  const auto g = record_10s();
  auto run_with = [&](bp::integrate::VectorIsa isa, bool history) {
    auto b = example_bridge();
    for (auto* side : {&b.left, &b.right}) side->restitution = GetParam().restitution;
    bp::integrate::SolverSettings s;
    s.integrator = GetParam().integrator;
    s.dt_s = 0.005;
    s.record_history = history;
    s.output_stride = 3;
    s.vector_isa = isa;
    return bp::integrate::simulate(bp::model::build_model(b, GetParam().model), g, s);
  };
  for (const bool history : {false, true})
  for (const auto isa : {bp::integrate::VectorIsa::kAvx, bp::integrate::VectorIsa::kAvx512}) {
    const auto narrow = run_with(bp::integrate::VectorIsa::kSse2, history);
    EXPECT_EQ(narrow.wide_kernel_steps, 0);
    const auto wide = run_with(isa, history);
    if (wide.wide_kernel_steps == 0) GTEST_SKIP() << "this CPU has no AVX: the lane kernel is not used";
    SCOPED_TRACE(std::string(isa == bp::integrate::VectorIsa::kAvx ? "AVX" : "AVX-512 where the CPU has it, else AVX") +
                 (history ? ", with history" : ""));
    EXPECT_EQ(wide.history.t_s.empty(), !history);
    // Most steps by the lanes, not a token few.
    EXPECT_GT(wide.wide_kernel_steps, wide.steps / 2);
    auto same = wide;
    same.wide_kernel_steps = narrow.wide_kernel_steps;  // (the one field that differs)
    expect_same_results(same, narrow);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Model2, WideVectors,
    ::testing::Values(Case{"Wilson", ModelKind::kClassicalImpact, IntegratorKind::kWilsonTheta, 0.6, 0.0},
                      Case{"Newmark", ModelKind::kClassicalImpact, IntegratorKind::kNewmark, 0.6, 0.0},
                      Case{"Exact", ModelKind::kClassicalImpact, IntegratorKind::kExact, 0.6, 0.0},
                      Case{"PlasticWilson", ModelKind::kClassicalImpact, IntegratorKind::kWilsonTheta, 0.0, 0.0},
                      Case{"PlasticExact", ModelKind::kClassicalImpact, IntegratorKind::kExact, 0.0, 0.0}),
    [](const auto& info) { return std::string(info.param.name); });

/// Model 3's analyses that differ only in their dampers (a calibration's) share their first
/// run of the kernel, up to where a gap first closes (SolverSettings::shared_start): every
/// result the same to the last bit as each analysis making that stretch itself, for dampers
/// that sub-step the analysis too, and with the exact integrator.
TEST(SharedStart, SameResultsToTheLastBit) {
  const auto g = record_10s();
  for (auto integrator : {IntegratorKind::kWilsonTheta, IntegratorKind::kExact}) {
    bp::integrate::SharedStart start;
    for (double c : {3.4e6, 1e5, 3.4e6, 6e7, 1e3, 6e7, 2e8}) {
      auto b = example_bridge();
      for (auto* side : {&b.left, &b.right}) side->equivalent_damping_N_s_per_m = c;
      const auto m = bp::model::build_model(b, ModelKind::kEquivalentDamper);
      bp::integrate::SolverSettings s;
      s.integrator = integrator;
      s.dt_s = 0.005;
      s.record_history = false;
      const auto own = bp::integrate::simulate(m, g, s);
      s.shared_start = &start;
      const auto shared = bp::integrate::simulate(m, g, s);
      SCOPED_TRACE(testing::Message() << bp::model::integrator_name(integrator) << ", c = " << c);
      ASSERT_FALSE(own.events.empty());
      expect_same_results(shared, own);
    }
    // From a kept state, Wilson: three of the four analyses on the step dt and the second
    // sub-stepped for 6e7; exact (whose key holds the dampers' rate): the repeated dampers.
    EXPECT_EQ(start.reused(), integrator == IntegratorKind::kExact ? 2 : 4);
  }
}

/// A thread keeps its last matrix exponentials by their inputs (Stepper::ExpCache): analyses
/// one after another in one thread whose states differ in damping only (model 3's dampers,
/// the pier's ratio) or in the step give each what it gives in a thread of its own, where
/// nothing is kept, to the last bit; and so does a repeated one.
TEST(ExpCache, SameResultsAsAFreshThread) {
  const auto g = record_10s();
  struct Run {
    double damper, pier_zeta, dt;
  };
  const Run runs[] = {{3.4e6, 0.05, 0.005}, {1e5, 0.05, 0.005}, {3.4e6, 0.02, 0.005},
                      {3.4e6, 0.05, 0.0025}, {3.4e6, 0.05, 0.005}};
  auto analysis = [&](const Run& r) {
    auto b = example_bridge();
    for (auto* side : {&b.left, &b.right}) side->equivalent_damping_N_s_per_m = r.damper;
    b.pier_damping_ratio = r.pier_zeta;
    bp::integrate::SolverSettings s;
    s.integrator = IntegratorKind::kExact;
    s.dt_s = r.dt;
    s.record_history = false;
    return bp::integrate::simulate(bp::model::build_model(b, ModelKind::kEquivalentDamper), g, s);
  };
  std::vector<bp::integrate::RunResult> in_turn;
  for (const Run& r : runs) in_turn.push_back(analysis(r));  // (this thread's cache filled as they go)
  for (std::size_t i = 0; i < std::size(runs); ++i) {
    bp::integrate::RunResult alone;
    std::thread([&] { alone = analysis(runs[i]); }).join();
    SCOPED_TRACE(testing::Message() << "run " << i);
    ASSERT_FALSE(alone.events.empty());
    expect_same_results(in_turn[i], alone);
  }
  // (Each run differs from the first in what it changes: the cache must tell them apart.)
  EXPECT_NE(in_turn[1].deck_peak_abs_x_m, in_turn[0].deck_peak_abs_x_m);
  EXPECT_NE(in_turn[2].deck_peak_abs_x_m, in_turn[0].deck_peak_abs_x_m);
  EXPECT_NE(in_turn[3].deck_peak_abs_x_m, in_turn[0].deck_peak_abs_x_m);
}

/// The record sampled once on the step grid (SolverSettings::sampled_ag, what a study and
/// a calibration share among their analyses) gives the results the engine's own sampling
/// gives, to the last bit; one sampled at another dt is not used.
TEST(SampledRecord, SameResultsToTheLastBit) {
  const auto g = record_10s();
  const double dt = 0.005;
  const std::vector<double> grid = bp::integrate::sample_record(g, dt);
  const std::vector<double> other = bp::integrate::sample_record(g, 2.0 * dt);
  EXPECT_EQ(grid.size(), static_cast<std::size_t>(std::ceil(g.analysis_end_s() / dt - 1e-9)) + 1);
  // (With history and without: model 2's AVX lanes run only without.)
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact, ModelKind::kEquivalentDamper})
    for (auto integrator : {IntegratorKind::kWilsonTheta, IntegratorKind::kExact})
      for (const bool history : {true, false}) {
        auto b = example_bridge();
        b.left.equivalent_damping_N_s_per_m = b.right.equivalent_damping_N_s_per_m = 2e6;  // model 3
        const auto m = bp::model::build_model(b, kind);
        auto run_with = [&](const std::vector<double>* sampled, double sampled_dt) {
          bp::integrate::SolverSettings s;
          s.integrator = integrator;
          s.dt_s = dt;
          s.record_history = history;
          if (sampled) s.sampled_ag = *sampled, s.sampled_dt_s = sampled_dt;
          return bp::integrate::simulate(m, g, s);
        };
        const auto own = run_with(nullptr, 0.0), shared = run_with(&grid, dt), wrong = run_with(&other, dt * 2.0);
        SCOPED_TRACE(bp::model::model_name(kind));
        SCOPED_TRACE(bp::model::integrator_name(integrator));
        SCOPED_TRACE(history ? "history" : "no history");
        ASSERT_GT(own.kernel_steps, own.steps / 2);
        for (const auto* r : {&shared, &wrong}) {
          EXPECT_EQ(r->events.size(), own.events.size());
          EXPECT_EQ(r->deck_peak_abs_x_m, own.deck_peak_abs_x_m);
          EXPECT_EQ(r->deck_peak_time_s, own.deck_peak_time_s);
          EXPECT_EQ(r->energy.input_J, own.energy.input_J);
          EXPECT_EQ(r->balance_error_rel, own.balance_error_rel);
          EXPECT_EQ(r->history.x_m, own.history.x_m);
        }
      }
}

TEST(Kernel, AGrazingContactIsSeenAsTheGeneralStepSeesIt) {
  // The deck alone undamped on its pier (model 1; model 2 with its abutments at rest),
  // set moving at v0 = (g - d) omega: free vibration that swings to within d of the right
  // gap. Where a step's ends are both clear but the deck passes the gap between them (a dip
  // of the switch inside the step), a kernel must hand the step to the general path, which
  // finds the contact. A sweep of d about the point where that happens at dt = 0.0137 s
  // (Wilson's d ~ 4.8e-5 m), every integrator, every kernel (model 2: the SSE2 one and the
  // AVX lanes where the CPU has them): the kernel and the general path record the same
  // contacts, and where there is none the peak stays short of the gap.
  auto b = example_bridge();
  b.pier_damping_ratio.reset();
  const double gap = b.right.gap_m, omega = std::sqrt(b.pier_stiffness_N_per_m / b.deck_mass_kg);
  const auto g = quiet(2.0, 0.0137);
  struct Path {
    ModelKind model;
    bp::integrate::VectorIsa isa;
  };
  for (const Path path : {Path{ModelKind::kGapSpring, bp::integrate::VectorIsa::kSse2},
                          Path{ModelKind::kClassicalImpact, bp::integrate::VectorIsa::kSse2},
                          Path{ModelKind::kClassicalImpact, bp::integrate::VectorIsa::kAvx512}})
    for (auto integrator : {IntegratorKind::kWilsonTheta, IntegratorKind::kNewmark, IntegratorKind::kHht,
                            IntegratorKind::kExact}) {
      int touching = 0, clear = 0;
      for (int i = -40; i <= 40; ++i) {
        const double d = 4.8e-5 + 2.5e-6 * i;
        b.initial_deck_velocity_m_s = (gap - d) * omega;
        SCOPED_TRACE(std::string(bp::model::model_name(path.model)) + ", " + bp::model::integrator_name(integrator) +
                     (path.isa == bp::integrate::VectorIsa::kSse2 ? ", SSE2" : ", widest") + ", d = " +
                     std::to_string(d));
        const auto m = bp::model::build_model(b, path.model);
        auto run = [&](bool kernel) {
          bp::integrate::SolverSettings s;
          s.integrator = integrator;
          s.dt_s = 0.0137;
          s.record_history = false;
          s.recurrence_kernel = kernel;
          s.vector_isa = path.isa;
          return bp::integrate::simulate(m, g, s);
        };
        const auto fast = run(true), slow = run(false);
        ASSERT_GT(fast.kernel_steps, 0);
        EXPECT_EQ(fast.closures_right, slow.closures_right);
        EXPECT_EQ(fast.impacts_right, slow.impacts_right);
        ASSERT_EQ(fast.events.size(), slow.events.size());
        for (std::size_t e = 0; e < fast.events.size(); ++e) EXPECT_NEAR(fast.events[e].t_s, slow.events[e].t_s, 1e-9);
        if (slow.events.empty()) {
          EXPECT_LE(fast.deck_max_x_m, gap) << "no contact recorded, so the deck stays short of the gap";
          ++clear;
        } else {
          ++touching;
        }
      }
      EXPECT_GT(touching, 10) << bp::model::integrator_name(integrator);
      EXPECT_GT(clear, 10) << bp::model::integrator_name(integrator);
    }
}

}  // namespace
