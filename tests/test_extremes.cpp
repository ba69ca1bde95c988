// The extremes of every dof and gap (SolverSettings::track_extremes): closed forms, the
// kernels against the general step, and nothing else changed by keeping them.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../src/integrate/detail/extremes.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
using bp::model::IntegratorKind;
using bp::model::ModelKind;

bp::integrate::RunResult run(const bp::model::Model& m, const bp::motion::GroundMotion& g, IntegratorKind integrator,
                             double dt, bool track, bool kernel = true) {
  bp::integrate::SolverSettings s;
  s.integrator = integrator;
  s.dt_s = dt;
  s.record_history = true;
  s.track_extremes = track;
  s.recurrence_kernel = kernel;
  return bp::integrate::simulate(m, g, s);
}

bp::model::BridgeSpec bridge_with_damper() {
  auto b = example_bridge();
  b.left.equivalent_damping_N_s_per_m = b.right.equivalent_damping_N_s_per_m = 2e6;
  return b;
}

TEST(Extremes, KeepingThemChangesNoOtherResultToTheLastBit) {
  const auto g = record_10s();
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact, ModelKind::kEquivalentDamper})
    for (auto integrator : {IntegratorKind::kWilsonTheta, IntegratorKind::kExact}) {
      SCOPED_TRACE(bp::model::model_name(kind));
      SCOPED_TRACE(bp::model::integrator_name(integrator));
      const auto m = bp::model::build_model(bridge_with_damper(), kind);
      const auto a = run(m, g, integrator, 0.005, false), b = run(m, g, integrator, 0.005, true);
      EXPECT_TRUE(a.x_max_m.empty());
      ASSERT_EQ(b.x_max_m.size(), static_cast<std::size_t>(m.dof()));
      EXPECT_EQ(a.deck_max_x_m, b.deck_max_x_m);
      EXPECT_EQ(a.deck_min_x_m, b.deck_min_x_m);
      EXPECT_EQ(a.deck_peak_time_s, b.deck_peak_time_s);
      EXPECT_EQ(a.energy.input_J, b.energy.input_J);
      EXPECT_EQ(a.energy.deck_impact_loss_J, b.energy.deck_impact_loss_J);
      EXPECT_EQ(a.energy.equivalent_damper_J, b.energy.equivalent_damper_J);
      EXPECT_EQ(a.balance_error_rel, b.balance_error_rel);
      ASSERT_EQ(a.events.size(), b.events.size());
      for (std::size_t i = 0; i < a.events.size(); ++i) EXPECT_EQ(a.events[i].t_s, b.events[i].t_s) << i;
      EXPECT_EQ(a.history.x_m, b.history.x_m);
      EXPECT_EQ(a.history.v_m_s, b.history.v_m_s);
      EXPECT_GT(b.kernel_steps, b.steps / 2) << "the kernels keep them too";
      // The deck's displacement extremes are the deck's own.
      EXPECT_EQ(b.x_max_m[m.deck], b.deck_max_x_m);
      EXPECT_EQ(b.x_min_m[m.deck], b.deck_min_x_m);
    }
}

TEST(Extremes, TheKernelsKeepTheGeneralStepsToRounding) {
  const auto g = record_10s();
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact, ModelKind::kEquivalentDamper})
    for (auto integrator : {IntegratorKind::kWilsonTheta, IntegratorKind::kExact}) {
      SCOPED_TRACE(bp::model::model_name(kind));
      SCOPED_TRACE(bp::model::integrator_name(integrator));
      const auto m = bp::model::build_model(bridge_with_damper(), kind);
      const auto fast = run(m, g, integrator, 0.005, true, true), slow = run(m, g, integrator, 0.005, true, false);
      const double xs = 1e-9 * fast.deck_peak_abs_x_m;  // the kernel's sums are in another order
      for (int i = 0; i < m.dof(); ++i) {
        const double vs = 1e-9 * std::max(std::abs(fast.v_max_m_s[i]), std::abs(fast.v_min_m_s[i]));
        EXPECT_NEAR(fast.x_max_m[i], slow.x_max_m[i], xs) << i;
        EXPECT_NEAR(fast.x_min_m[i], slow.x_min_m[i], xs) << i;
        EXPECT_NEAR(fast.v_max_m_s[i], slow.v_max_m_s[i], vs) << i;
        EXPECT_NEAR(fast.v_min_m_s[i], slow.v_min_m_s[i], vs) << i;
      }
      for (std::size_t i = 0; i < m.gaps.size(); ++i)
        EXPECT_NEAR(fast.gap_rate_max_m_s[i], slow.gap_rate_max_m_s[i], 1e-9 * fast.gap_rate_max_m_s[i]) << i;
      if (kind == ModelKind::kEquivalentDamper) {
        EXPECT_GT(fast.gap_rate_max_m_s[0], 0.0) << "the right gap closes under the record";
        EXPECT_GT(fast.gap_rate_max_m_s[1], 0.0) << "the left one too";
      }
    }
}

TEST(Extremes, AFreeAbutmentReachesItsClosedFormAmplitudeOnEachBranch) {
  // Model 2 with gaps that never close: each abutment a free oscillator on its bilinear soil
  // spring. From x = 0 at v0 it reaches v0 / omega on the branch it moves into, and after a
  // half period of that branch comes back at -v0 onto the other: -v0 / omega' there.
  auto b = example_bridge();
  b.left.gap_m = b.right.gap_m = 1.0;
  b.pier_damping_ratio.reset();
  b.right.tension_stiffness_N_per_m = 0.4e8;  // softer pulled away from the fill
  b.right.initial_velocity_m_s = 0.1;         // into the right fill (compression): k first
  const auto m = bp::model::build_model(b, ModelKind::kClassicalImpact);
  bp::motion::MotionRequest q;
  q.source = "builtin:quiet?duration=2&dt=0.0173";  // a step that no half period is a multiple of
  const auto g = bp::motion::read_motion(q);
  const auto r = run(m, g, IntegratorKind::kExact, g.dt_s, true);
  const double w_c = std::sqrt(1.5e8 / 2e5), w_t = std::sqrt(0.4e8 / 2e5), v0 = 0.1;
  const int right = 2;
  EXPECT_NEAR(r.x_max_m[right], v0 / w_c, 1e-13);
  EXPECT_NEAR(r.x_min_m[right], -v0 / w_t, 1e-13);
  EXPECT_EQ(r.v_max_m_s[right], v0) << "the initial state";
  EXPECT_NEAR(r.v_min_m_s[right], -v0, 1e-15) << "at x = 0, where the branch changes: an event";
  BP_MEASURED("free abutment, bilinear soil: x_max error %.1e m, x_min error %.1e m",
              std::abs(r.x_max_m[right] - v0 / w_c), std::abs(r.x_min_m[right] + v0 / w_t));
  // The left abutment and the deck never moved.
  EXPECT_EQ(r.x_max_m[0], 0.0);
  EXPECT_EQ(r.v_min_m_s[1], 0.0);

  // With linear soil no event marks x = 0: the velocity's extreme -v0 falls inside a step,
  // where its cubic Hermite interpolant finds it to about (omega h)^4 / 384 of v0 (here
  // 1.3e-5), and the step ends (the history's rows) only to about (omega h)^2 / 8.
  b.right.tension_stiffness_N_per_m = b.right.stiffness_N_per_m;
  const auto lin = run(bp::model::build_model(b, ModelKind::kClassicalImpact), g, IntegratorKind::kExact, g.dt_s, true);
  const double h = g.dt_s, bound = std::pow(w_c * h, 4) / 384.0 * v0;
  EXPECT_NEAR(lin.v_min_m_s[right], -v0, bound);
  EXPECT_NEAR(lin.x_min_m[right], -v0 / w_c, 1e-13);
  double ends = 0.0;  // the best of the history's samples
  for (std::size_t i = 0; i < lin.history.t_s.size(); ++i) ends = std::min(ends, lin.history.v_m_s[i * 3 + right]);
  EXPECT_GT(std::abs(ends + v0), 10.0 * std::abs(lin.v_min_m_s[right] + v0)) << "the interior matters here";
  BP_MEASURED("free abutment, linear soil: v_min error %.1e m/s (bound %.1e; best step end %.1e)",
              std::abs(lin.v_min_m_s[right] + v0), bound, std::abs(ends + v0));
}

TEST(Extremes, AGapsRateIsTheLargestSpeedWhileItIsEngaged) {
  // Model 3 under the record: the rate of each gap against a dense sampling of the exact
  // trajectory (the exact integrator at a tenth of the step, its history rows while the
  // gap is closed, and its closings and openings), which can only fall short of the true
  // maximum.
  const auto g = record_10s();
  const auto m = bp::model::build_model(bridge_with_damper(), ModelKind::kEquivalentDamper);
  const auto r = run(m, g, IntegratorKind::kExact, 0.005, true);
  const auto fine = run(m, g, IntegratorKind::kExact, 0.0005, false);
  double right = 0.0, left = 0.0;
  for (std::size_t i = 0; i < fine.history.t_s.size(); ++i) {
    const double x = fine.history.x_m[i], v = fine.history.v_m_s[i];
    if (x > m.gaps[0].gap_m) right = std::max(right, std::abs(v));
    if (-x > m.gaps[1].gap_m) left = std::max(left, std::abs(v));
  }
  // The rate at a closing or an opening, located exactly, is the engaged range's edge.
  for (const auto& e : fine.events) {
    if (e.kind != bp::integrate::EventKind::kClose && e.kind != bp::integrate::EventKind::kOpen) continue;
    double& edge = e.side == bp::model::Side::kRight ? right : left;
    edge = std::max(edge, std::abs(e.closing_speed_m_s));
  }
  ASSERT_GT(right, 0.0);
  ASSERT_GT(left, 0.0);
  EXPECT_GE(r.gap_rate_max_m_s[0], right * (1 - 1e-9));
  EXPECT_GE(r.gap_rate_max_m_s[1], left * (1 - 1e-9));
  EXPECT_LT(r.gap_rate_max_m_s[0], right * 1.001);
  EXPECT_LT(r.gap_rate_max_m_s[1], left * 1.001);
}

TEST(Extremes, APeakInsideAStepThatStartsWithinTheRangeIsSeen) {
  // The deck's range so far is [-1, 1] m; a step of h = 0.2 s from x0 = 0.9 m at
  // v0 = 2 m/s, a0 = 0 to a1 = -80 m/s2 follows the cubic x0 + v0 s + (a1 - a0) s^3 / (6h),
  // whose velocity 2 - 200 s^2 vanishes at s = 0.1 s, inside, at x = 1.033 m: a new maximum
  // although the step starts inside the range (the reach bound must not skip it).
  bp::integrate::RunResult r;
  r.deck_max_x_m = 1.0, r.deck_min_x_m = -1.0, r.deck_peak_abs_x_m = 1.0, r.deck_peak_time_s = 0.0;
  const double x0 = 0.9, v0 = 2.0, a0 = 0.0, h = 0.2, a1 = -80.0;
  bp::integrate::detail::DeckExtremes e(r);
  e.note_cubic(x0, v0, a0, a1, 5.0, h);
  e.to(r);
  const double s = 0.1, peak = x0 + v0 * s + (a1 - a0) * s * s * s / (6.0 * h);
  ASSERT_GT(peak, 1.0);
  EXPECT_NEAR(r.deck_max_x_m, peak, 1e-15);
  EXPECT_NEAR(r.deck_peak_time_s, 5.0 + s, 1e-15);
  // And a quantity's range on its cubic (Range::note_cubic), the same way.
  bp::integrate::detail::Range q;
  q.note(1.0), q.note(-1.0);
  q.note_cubic(x0, v0, 0.5 * a0, (a1 - a0) / (6.0 * h), h);
  EXPECT_NEAR(q.max, peak, 1e-15);
}

}  // namespace
