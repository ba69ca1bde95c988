// Extreme but valid inputs finish correctly: stiffness ratios of 1e6, gaps of 0, e of 0 and
// 1, a record of a million points.

#include <cmath>

#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
using bp::model::ModelKind;

TEST(Robustness, StiffnessRatioOfAMillionIsSubSteppedAndBalances) {
  auto b = example_bridge();
  b.left.stiffness_N_per_m = b.right.stiffness_N_per_m = 1e6 * b.pier_stiffness_N_per_m;
  b.left.tension_stiffness_N_per_m = b.right.tension_stiffness_N_per_m = b.left.stiffness_N_per_m;
  const auto g = record_10s();
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact}) {
    const auto m = bp::model::build_model(b, kind);
    const auto r = run(m, g, 0.005);
    bp::integrate::SolverSettings ex;
    ex.integrator = bp::model::IntegratorKind::kExact;
    ex.dt_s = 0.005;
    ex.record_history = false;
    const auto x = bp::integrate::simulate(m, g, ex);
    BP_MEASURED("k_abutment / k_pier = 1e6, %s: Wilson %d sub-steps per step, balance %.2e, peak %.5f m; "
                "exact balance %.2e, peak %.5f m",
                bp::model::model_name(kind), r.substeps_per_step, r.balance_error_rel, r.deck_peak_abs_x_m,
                x.balance_error_rel, x.deck_peak_abs_x_m);
    EXPECT_GT(r.substeps_per_step, 1);
    // Wilson's algorithmic damping takes energy out of the very stiff modes (model 2's
    // abutments ring at 2.5 kHz on such soil): the ledger shows it, the exact one does not.
    EXPECT_LT(r.balance_error_rel, 0.2);
    EXPECT_LT(x.balance_error_rel, 1e-6);
    EXPECT_NEAR(r.deck_peak_abs_x_m, x.deck_peak_abs_x_m, 0.02 * x.deck_peak_abs_x_m);
    // The stiff abutments stop the deck a hair past the gap.
    if (kind == ModelKind::kGapSpring) {
      EXPECT_LT(x.deck_peak_abs_x_m, b.right.gap_m * 1.01);
    }
  }
}

TEST(Robustness, ZeroGapsAndExtremeRestitution) {
  const auto g = record_10s();
  for (double gap : {0.0, 0.025})
    for (double e : {0.0, 1.0}) {
      auto b = example_bridge();
      b.left.gap_m = b.right.gap_m = gap;
      b.left.restitution = b.right.restitution = e;
      b.left.equivalent_damping_N_s_per_m = b.right.equivalent_damping_N_s_per_m = 1e6;
      for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact, ModelKind::kEquivalentDamper}) {
        const auto m = bp::model::build_model(b, kind);
        const auto r = run(m, g, 0.001, true);
        EXPECT_LT(r.balance_error_rel, 2e-3) << gap << " " << e << " " << bp::model::model_name(kind);
        EXPECT_TRUE(std::isfinite(r.deck_peak_abs_x_m));
        if (kind == ModelKind::kClassicalImpact) {
          double dmin = 1e9;
          for (std::size_t i = 0; i < r.history.t_s.size(); ++i)
            for (const auto& p : m.impacts)
              dmin = std::min(dmin, p.gap_m - (r.history.x_m[i * 3 + p.a] - r.history.x_m[i * 3 + p.b]));
          EXPECT_GE(dmin, -1e-9) << gap << " " << e;
          if (e == 1.0) {
            EXPECT_EQ(r.energy.impact_dissipated_J, 0.0);
          }
        }
      }
    }
}

TEST(Robustness, AMillionPointRecordWithoutHistory) {
  const auto g = builtin("sine", {{"amplitude", 3.0}, {"frequency", 1.2}, {"duration", 10.0}, {"dt", 1e-5}});
  ASSERT_EQ(g.points(), 1000001u);
  const auto m = bp::model::build_model(example_bridge(), ModelKind::kClassicalImpact);
  const auto r = run(m, g, 1e-5);
  EXPECT_EQ(r.steps, 1000000);
  EXPECT_TRUE(r.history.t_s.empty());
  EXPECT_LT(r.balance_error_rel, 1e-6);
  EXPECT_GT(r.impacts_left + r.impacts_right, 0);
}

}  // namespace
