// Mirror symmetry: a bridge the same on both sides, set moving at +v0 and at -v0, moves as
// its own mirror image: every displacement negated, the left abutment's part played by the
// right, the same events at the same times on the other side, the same energies. Every
// model (model 3 with both dampers), every integrator; a one-sided slip (a clamp on one side
// only, the soil branches of one abutment swapped) breaks it.

#include <cmath>
#include <string>
#include <vector>

#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
using bp::model::IntegratorKind;
using bp::model::ModelKind;

struct Variant {
  ModelKind model;
  bp::model::DamperVariant damper;
};

bp::model::BridgeSpec symmetric_bridge(bp::model::DamperVariant damper, double v0) {
  auto b = example_bridge();
  for (auto* a : {&b.left, &b.right}) {
    a->tension_stiffness_N_per_m = 0.5e8;       // bilinear soil: its branches must mirror too
    a->equivalent_damping_N_s_per_m = 2.5e6;  // model 3
  }
  b.damper = damper;
  b.initial_deck_velocity_m_s = v0;
  return b;
}

bp::integrate::RunResult run(const bp::model::BridgeSpec& b, ModelKind kind, IntegratorKind integrator) {
  bp::integrate::SolverSettings s;
  s.integrator = integrator;
  s.dt_s = 0.005;
  s.record_history = true;
  return bp::integrate::simulate(bp::model::build_model(b, kind), quiet(3.0, 0.005), s);
}

/// The full dof of the mirror image: model 2's left abutment (0) and right one (2) swap.
int mirror_dof(ModelKind kind, int dof, int n) { return kind == ModelKind::kClassicalImpact ? n - 1 - dof : dof; }

TEST(Mirror, EveryModelAndIntegratorMovesAsItsOwnMirrorImage) {
  const Variant variants[] = {{ModelKind::kGapSpring, bp::model::DamperVariant::kPlain},
                              {ModelKind::kClassicalImpact, bp::model::DamperVariant::kPlain},
                              {ModelKind::kEquivalentDamper, bp::model::DamperVariant::kPlain},
                              {ModelKind::kEquivalentDamper, bp::model::DamperVariant::kCompressionOnly}};
  for (const auto& v : variants)
    for (auto integrator : {IntegratorKind::kWilsonTheta, IntegratorKind::kNewmark, IntegratorKind::kHht,
                            IntegratorKind::kExact}) {
      SCOPED_TRACE(std::string(bp::model::model_name(v.model)) +
                   (v.damper == bp::model::DamperVariant::kCompressionOnly ? " (compression-only)" : "") + ", " +
                   bp::model::integrator_name(integrator));
      const auto pos = run(symmetric_bridge(v.damper, 0.6), v.model, integrator);
      const auto neg = run(symmetric_bridge(v.damper, -0.6), v.model, integrator);
      ASSERT_GE(pos.events.size(), 4u) << "both abutments must be reached";
      ASSERT_EQ(pos.events.size(), neg.events.size());
      const double x_scale = pos.deck_peak_abs_x_m, v_scale = 0.6;
      for (std::size_t i = 0; i < pos.events.size(); ++i) {
        const auto &a = pos.events[i], &b = neg.events[i];
        EXPECT_NEAR(a.t_s, b.t_s, 1e-12) << i;
        EXPECT_EQ(a.kind, b.kind) << i;
        EXPECT_NE(a.side, b.side) << i;
        EXPECT_NEAR(a.closing_speed_m_s, b.closing_speed_m_s, 1e-12 * v_scale) << i;
        EXPECT_NEAR(a.deck_v_after_m_s, -b.deck_v_after_m_s, 1e-12 * v_scale) << i;
        EXPECT_NEAR(a.dissipated_J, b.dissipated_J, 1e-9 + 1e-12 * std::abs(a.dissipated_J)) << i;
      }
      EXPECT_EQ(pos.closures_left, neg.closures_right);
      EXPECT_EQ(pos.impacts_right, neg.impacts_left);
      EXPECT_NEAR(pos.deck_max_x_m, -neg.deck_min_x_m, 1e-12 * x_scale);
      EXPECT_NEAR(pos.deck_min_x_m, -neg.deck_max_x_m, 1e-12 * x_scale);
      const double e_scale = 1e-11 * (std::abs(pos.energy.input_J) + pos.energy.initial_J);
      EXPECT_NEAR(pos.energy.damping_J, neg.energy.damping_J, e_scale);
      EXPECT_NEAR(pos.energy.impact_dissipated_J, neg.energy.impact_dissipated_J, e_scale);
      EXPECT_NEAR(pos.energy.deck_impact_loss_J, neg.energy.deck_impact_loss_J, e_scale);
      EXPECT_NEAR(pos.energy.equivalent_damper_J, neg.energy.equivalent_damper_J, e_scale);
      EXPECT_NEAR(pos.energy.strain_J, neg.energy.strain_J, e_scale);
      const auto& hp = pos.history;
      const auto& hn = neg.history;
      ASSERT_EQ(hp.t_s.size(), hn.t_s.size());
      const int n = hp.dof;
      double worst = 0.0;
      for (std::size_t r = 0; r < hp.t_s.size(); ++r)
        for (int d = 0; d < n; ++d)
          worst = std::max(worst, std::abs(hp.x_m[r * n + d] + hn.x_m[r * n + mirror_dof(v.model, d, n)]));
      EXPECT_LT(worst, 1e-12 * x_scale) << "x(t) of +v0 is -x(t) of -v0, side for side";
    }
}

}  // namespace
