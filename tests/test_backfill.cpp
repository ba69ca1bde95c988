// A backfill with a passive capacity behind its gap (model::GapSpring::capacity_N,
// elements/yielding_gap.cpp; OpenSees' ElasticPPGap with damage): against a closed form, on
// the kernels and off, with every integrator, and its set kept as a larger gap.

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "bridgepound/contact/analysis.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/export/opensees.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/run/response.hpp"
#include "bridgepound/run/run.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
using bp::integrate::EventKind;
using bp::model::IntegratorKind;

/// A deck (1 kg) on a pier k_p, moving at v0 towards a backfill (k, P) behind the gap g.
bp::model::Model deck_into_backfill(double kp, double g, double k, double p, double v0, double c = 0.0) {
  bp::model::Model m;
  m.kind = bp::model::ModelKind::kGapSpring;
  m.masses = {{"deck", 1.0}};
  m.deck = 0;
  m.ground_springs = {{0, kp, kp}};
  bp::model::GapSpring gap{0, bp::model::kGround, g, k, c, false, bp::model::Side::kRight};
  gap.capacity_N = p;
  m.gaps = {gap};
  m.initial_x_m = {0.0};
  m.initial_v_m_s = {v0};
  return m;
}

bp::integrate::RunResult run_model(const bp::model::Model& m, double duration, double dt,
                                   IntegratorKind integrator = IntegratorKind::kExact, bool kernel = true) {
  bp::integrate::SolverSettings s;
  s.integrator = integrator;
  s.dt_s = dt;
  s.record_history = true;
  s.track_extremes = true;
  s.recurrence_kernel = kernel;
  return bp::integrate::simulate(m, quiet(duration, dt), s);
}

TEST(Backfill, AFreeDeckYieldsItsFillAndLeavesAtTheClosedFormTimes) {
  // No pier: the deck closes the gap at g / v0; the spring (w = sqrt(k/m)) reaches P after
  // asin(P / (v0 sqrt(k m))) / w at speed v_y; at P it decelerates at P/m for m v_y / P,
  // pushing the fill back by s = m v_y^2 / (2P); it unloads there and, a quarter period
  // later, leaves at g + s with the speed P / sqrt(k m) the spring gives back.
  const double g = 0.02, k = 400.0, p = 2.0, v0 = 0.5, w = std::sqrt(k);
  const auto r = run_model(deck_into_backfill(0.0, g, k, p, v0), 2.0, 0.01);
  const double t_c = g / v0, t_y = t_c + std::asin(p / (v0 * w)) / w, v_y = v0 * std::cos(std::asin(p / (v0 * w)));
  const double t_u = t_y + v_y / p, s = v_y * v_y / (2.0 * p), t_o = t_u + std::numbers::pi / (2.0 * w);
  ASSERT_EQ(r.events.size(), 4u);
  const EventKind kinds[] = {EventKind::kClose, EventKind::kYield, EventKind::kUnload, EventKind::kOpen};
  const double times[] = {t_c, t_y, t_u, t_o};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(r.events[i].kind, kinds[i]) << i;
    EXPECT_NEAR(r.events[i].t_s, times[i], 1e-9) << i;
  }
  EXPECT_NEAR(r.events[3].closing_speed_m_s, -p / w, 1e-9);
  EXPECT_NEAR(r.gap_sets_m.at(0), s, 1e-12);
  EXPECT_NEAR(r.deck_max_x_m, g + s + p / k, 1e-12);
  EXPECT_NEAR(r.energy.plastic_J, p * s, 1e-12);
  EXPECT_LT(r.balance_error_rel, 1e-10);
  EXPECT_EQ(r.closures_right, 1);
  BP_MEASURED("backfill, free deck: yield %.12f s (closed form %.12f), unloading %.12f (%.12f), opening %.12f "
              "(%.12f), set %.12g m (%.12g)", r.events[1].t_s, t_y, r.events[2].t_s, t_u, r.events[3].t_s, t_o,
              r.gap_sets_m[0], s);
}

struct GeneralAndKernel {
  bp::integrate::RunResult general, kernel;
};

/// The model under a 3 m/s2, 1.2 Hz sine for 8 s, exact at dt 0.005, tracking extremes: on
/// the general path alone and with the recurrence kernels.
GeneralAndKernel sine_runs(const bp::model::Model& m) {
  bp::integrate::SolverSettings s;
  s.integrator = IntegratorKind::kExact, s.dt_s = 0.005, s.record_history = true, s.track_extremes = true;
  const auto g = sine(3.0, 1.2, 8.0, 0.005);
  s.recurrence_kernel = false;
  GeneralAndKernel r{bp::integrate::simulate(m, g, s), {}};
  s.recurrence_kernel = true;
  r.kernel = bp::integrate::simulate(m, g, s);
  return r;
}

/// Every event of the general path on the kernels, of its kind and at its time to 1e-9 s.
void expect_same_events(const bp::integrate::RunResult& general, const bp::integrate::RunResult& kernel) {
  ASSERT_EQ(kernel.events.size(), general.events.size());
  for (std::size_t i = 0; i < general.events.size(); ++i) {
    EXPECT_EQ(kernel.events[i].kind, general.events[i].kind) << i;
    EXPECT_NEAR(kernel.events[i].t_s, general.events[i].t_s, 1e-9) << i;
  }
}

TEST(Backfill, ItsSetIsKeptAsALargerGap) {
  // On an undamped pier the deck leaves the fill at g + s and swings back: it meets the fill
  // again where it left it only if the gap is now g + s, and then (the pier's energy
  // conserved) at the speed it left with. At g it would arrive faster.
  const double g = 0.02, k = 400.0, p = 2.0, kp = 40.0;
  const auto r = run_model(deck_into_backfill(kp, g, k, p, 0.5), 3.0, 0.01);
  ASSERT_GE(r.events.size(), 5u);
  ASSERT_EQ(r.events[3].kind, EventKind::kOpen);
  ASSERT_EQ(r.events[4].kind, EventKind::kClose);
  EXPECT_GT(r.gap_sets_m.at(0), 0.0);
  EXPECT_NEAR(r.events[4].closing_speed_m_s, -r.events[3].closing_speed_m_s, 1e-9);
  EXPECT_LE(r.deck_max_x_m, g + r.gap_sets_m[0] + p / k + 1e-12);
  EXPECT_LT(r.balance_error_rel, 1e-10);
}

TEST(Backfill, WithoutDamageItRecoversItsSetAndTheDeckMeetsItAtTheOriginalGap) {
  // backfill_set = "recovered" (ElasticPPGap without damage): the deck leaves the fill where
  // its force is 0, at g + s, and swinging back past g takes the whole set back; it meets the
  // fill again at g, faster than it left by the pier's energy between g + s and g.
  const double g = 0.02, k = 400.0, p = 2.0, kp = 40.0;
  auto m = deck_into_backfill(kp, g, k, p, 0.5);
  m.gaps[0].recovers = true;
  const auto r = run_model(m, 3.0, 0.01);
  ASSERT_GE(r.events.size(), 5u);
  ASSERT_EQ(r.events[3].kind, EventKind::kOpen);
  ASSERT_EQ(r.events[4].kind, EventKind::kClose);
  const auto kept = run_model(deck_into_backfill(kp, g, k, p, 0.5), 3.0, 0.01);
  const double set = kept.gap_sets_m.at(0);  // the set of the first push, the same in both
  ASSERT_GT(set, 0.0);
  EXPECT_NEAR(r.events[3].t_s, kept.events[3].t_s, 1e-12);
  const double v_left = -r.events[3].closing_speed_m_s;
  EXPECT_NEAR(r.events[4].closing_speed_m_s, std::sqrt(v_left * v_left + kp * ((g + set) * (g + set) - g * g)), 1e-9);
  EXPECT_LT(r.events[4].t_s, kept.events[4].t_s);
  EXPECT_LT(r.balance_error_rel, 1e-10);
}

TEST(Backfill, WithoutDamageTheKernelAgreesWithTheGeneralPath) {
  // Under a sine the deck turns both while the fill recovers (it closes again there) and
  // after it has recovered its whole set.
  auto m = deck_into_backfill(40.0, 0.01, 400.0, 1.0, 0.0);
  m.gaps[0].recovers = true;
  const auto [general, kernel] = sine_runs(m);
  ASSERT_GT(general.energy.plastic_J, 0.0);
  ASSERT_NO_FATAL_FAILURE(expect_same_events(general, kernel));
  int closes = 0;
  for (const auto& e : general.events) closes += e.kind == EventKind::kClose;
  EXPECT_GT(closes, 3);
  EXPECT_GT(kernel.kernel_steps, kernel.steps / 2);
  EXPECT_NEAR(kernel.energy.plastic_J, general.energy.plastic_J, 1e-9 * general.energy.plastic_J);
  EXPECT_LT(kernel.balance_error_rel, 1e-10);
  EXPECT_LT(general.balance_error_rel, 1e-10);
  // The kept set's run differs: it is a different law.
  m.gaps[0].recovers = false;
  EXPECT_NE(sine_runs(m).kernel.events.size(), general.events.size());
}

TEST(Backfill, AHyperbolicFillBalancesAndTheKernelAgreesWithTheGeneralPath) {
  // A deck on its pier shaken by a sine into a hyperbolic fill (K 400 N/m, F_ult 4 N, R_f 0.7,
  // K_ur 600 N/m), with and without a model-3 damper: every event of the general path on the
  // kernels, the ledger's balance, and the plastic work W(d_max) - F(d_max)^2 / 2 K_ur.
  for (double c : {0.0, 3.0}) {
    auto m = deck_into_backfill(40.0, 0.01, 400.0, 1.0, 0.0, c);
    const auto fit = bp::model::hyperbolic_fit(400.0, 0.7, 4.0);
    m.gaps[0].envelope_m = fit.d_m, m.gaps[0].envelope_N = fit.force_N, m.gaps[0].unload_stiffness_N_per_m = 600.0;
    const auto [general, kernel] = sine_runs(m);
    int unloads = 0, returns = 0;
    for (const auto& e : general.events) unloads += e.kind == EventKind::kUnload, returns += e.kind == EventKind::kYield;
    EXPECT_GT(unloads, 3);
    EXPECT_GT(returns, 1);
    ASSERT_NO_FATAL_FAILURE(expect_same_events(general, kernel));
    EXPECT_GT(kernel.kernel_steps, kernel.steps / 2);
    const double d = general.x_max_m.at(0) - 0.01;
    const double f = bp::model::envelope_force(m.gaps[0], d);
    EXPECT_NEAR(general.energy.plastic_J, bp::model::envelope_work(m.gaps[0], d) - 0.5 * f * f / 600.0,
                1e-9 * general.energy.plastic_J);
    EXPECT_NEAR(kernel.energy.plastic_J, general.energy.plastic_J, 1e-9 * general.energy.plastic_J);
    EXPECT_NEAR(kernel.gap_sets_m[0], general.gap_sets_m[0], 1e-11);
    EXPECT_LT(kernel.balance_error_rel, 1e-10);
    EXPECT_LT(general.balance_error_rel, 1e-10);
    std::printf("[ MEASURED ] hyperbolic fill under a sine (c = %g): %zu events, set %.6f m, plastic work %.6g J, "
                "balance %.2e (general) %.2e (kernel)\n",
                c, general.events.size(), general.gap_sets_m[0], general.energy.plastic_J, general.balance_error_rel,
                kernel.balance_error_rel);
  }
}

TEST(Backfill, TheKernelAndEveryIntegratorAgreeWithTheGeneralPath) {
  // A deck on its pier shaken by a sine into a yielding fill (with a model-3 damper too).
  for (double c : {0.0, 3.0}) {
    auto m = deck_into_backfill(40.0, 0.01, 400.0, 1.0, 0.0, c);
    const auto [general, kernel] = sine_runs(m);
    ASSERT_GT(general.energy.plastic_J, 0.0);
    ASSERT_NO_FATAL_FAILURE(expect_same_events(general, kernel));
    EXPECT_GT(kernel.kernel_steps, kernel.steps / 2);
    EXPECT_NEAR(kernel.gap_sets_m[0], general.gap_sets_m[0], 1e-11);
    EXPECT_NEAR(kernel.energy.plastic_J, general.energy.plastic_J, 1e-9 * general.energy.plastic_J);
    EXPECT_LT(kernel.balance_error_rel, 1e-10);
    EXPECT_LT(general.balance_error_rel, 1e-10);
    for (auto integ : {IntegratorKind::kWilsonTheta, IntegratorKind::kNewmark}) {
      bp::integrate::SolverSettings s;
      s.integrator = integ, s.dt_s = 0.0005, s.record_history = true, s.track_extremes = true;
      const auto r = bp::integrate::simulate(m, sine(3.0, 1.2, 8.0, 0.005), s);
      EXPECT_NEAR(r.gap_sets_m[0], general.gap_sets_m[0], 2e-3 * general.gap_sets_m[0]) << bp::model::integrator_name(integ);
      EXPECT_LT(r.balance_error_rel, 1e-4);
    }
  }
}

TEST(Backfill, AnInitialForceBeyondTheCapacityIsRefused) {
  auto m = deck_into_backfill(40.0, 0.01, 400.0, 1.0, 0.0);
  m.initial_x_m = {0.02};  // k (0.02 - 0.01) = 4 N > 1 N
  EXPECT_THROW(run_model(m, 1.0, 0.01), bp::InputError);
}

}  // namespace

namespace {

/// The example bridge's text with its [abutments] table's stiffness line replaced.
std::string bridge_text(const std::string& abutment_lines) {
  return "[deck]\nmass = 8e5\n[pier]\nstiffness = 4.93e7\ndamping_ratio = 0.05\n[abutments]\ngap = 0.025\nmass = 2e5\n"
         "restitution = 0.6\n" + abutment_lines;
}

std::string error_of(const std::string& abutment_lines) {
  try {
    bp::io::parse_bridge(bridge_text(abutment_lines), "b.toml");
  } catch (const bp::InputError& e) {
    return e.what();
  }
  return "";
}

constexpr double kKipPerIn = 4448.2216152605 / 0.0254, kKip = 4448.2216152605;

TEST(Backfill, CaltransAbutmentsFromTheirBackwall) {
  // SDC 2.0: K = w (5.5 h + 20) R_sk kip/in, P = w 5.5 h^2.5 / (1 + 2.37 h) R_sk kip, w and h
  // in ft, R_sk = exp(-skew / 45 deg); SDC 1.7: K = 50 w (h / 5.5) kip/in, P = 5 ksf w h (h / 5.5).
  const std::string wall = "backwall_width = \"40 ft\"\nbackwall_height = \"6 ft\"\n";
  auto b = bp::io::parse_bridge(bridge_text("backfill = \"caltrans-sdc-2.0\"\n" + wall), "b.toml");
  EXPECT_NEAR(b.right.stiffness_N_per_m / kKipPerIn, 2120.0, 1e-9);
  EXPECT_NEAR(*b.left.passive_capacity_N / kKip, 40 * 5.5 * std::pow(6.0, 2.5) / (1 + 2.37 * 6), 1e-9);
  EXPECT_EQ(b.left.tension_stiffness_N_per_m, b.left.stiffness_N_per_m);
  b = bp::io::parse_bridge(bridge_text("backfill = \"caltrans-sdc-2.0\"\n" + wall + "[abutments.left]\nskew = 30\n"),
                           "b.toml");
  EXPECT_NEAR(b.left.stiffness_N_per_m / kKipPerIn, 2120.0 * std::exp(-30.0 / 45.0), 1e-9);
  EXPECT_NEAR(b.right.stiffness_N_per_m / kKipPerIn, 2120.0, 1e-9);
  b = bp::io::parse_bridge(bridge_text("backfill = \"caltrans-sdc-1.7\"\n" + wall), "b.toml");
  EXPECT_NEAR(b.right.stiffness_N_per_m / kKipPerIn, 50.0 * 40 * 6 / 5.5, 1e-9);
  EXPECT_NEAR(*b.right.passive_capacity_N / kKip, 5.0 * 40 * 6 * 6 / 5.5, 1e-9);
  // SDC 2.0 clips h to 2..10 ft, and says so.
  b = bp::io::parse_bridge(bridge_text("backfill = \"caltrans-sdc-2.0\"\nbackwall_width = \"40 ft\"\n"
                                       "backwall_height = \"12 ft\"\n"),
                           "b.toml");
  EXPECT_NEAR(b.right.stiffness_N_per_m / kKipPerIn, 40 * (55.0 + 20.0), 1e-9);
  ASSERT_EQ(b.warnings.size(), 2u);  // (one per side)
  EXPECT_NE(b.warnings[0].find("b.toml:12"), std::string::npos) << b.warnings[0];
  EXPECT_NE(b.warnings[0].find("10 ft is used"), std::string::npos) << b.warnings[0];
}

TEST(Backfill, ItsKeysAreCheckedAgainstItsLaw) {
  auto has = [](const std::string& lines, const std::string& what) {
    const std::string m = error_of(lines);
    EXPECT_NE(m.find(what), std::string::npos) << lines << " gave: " << m;
  };
  has("stiffness = 1.5e8\npassive_capacity = 1e6\n", "b.toml:11: key 'abutments.passive_capacity'");
  has("stiffness = 1.5e8\nbackfill = \"elastoplastic\"\n", "missing: the elastoplastic backfill's passive capacity");
  has("stiffness = 1.5e8\nbackfill = \"plastic\"\n", "abutments.backfill");
  has("stiffness = 1.5e8\nbackfill = \"caltrans-sdc-2.0\"\nbackwall_width = 12\nbackwall_height = 2\n",
      "b.toml:10: key 'abutments.stiffness'");
  has("backfill = \"caltrans-sdc-2.0\"\nbackwall_width = 12\nbackwall_height = 2\n[abutments.left]\nstiffness = 1e8\n",
      "key 'abutments.left.stiffness'");
  has("backfill = \"caltrans-sdc-2.0\"\nbackwall_width = 12\n", "missing: the backwall's width and height");
  has("backfill = \"caltrans-sdc-1.7\"\nbackwall_width = 12\nbackwall_height = 2\nskew = 20\n", "abutments.skew");
  has("backfill = \"caltrans-sdc-2.0\"\nbackwall_width = 12\nbackwall_height = 2\nskew = 70\n", "0 to 66 degrees");
  has("stiffness = 1.5e8\nbackwall_width = 12\n", "abutments.backwall_width");
  EXPECT_EQ(error_of("stiffness = 1.5e8\nbackfill = \"elastoplastic\"\npassive_capacity = \"1200 kip\"\n"), "");
  has("stiffness = 1.5e8\nbackfill_set = \"recovered\"\n", "b.toml:11: key 'abutments.backfill_set'");
  has("stiffness = 1.5e8\nbackfill = \"elastoplastic\"\npassive_capacity = 1e6\nbackfill_set = \"gone\"\n",
      "expected \"kept\"");
  // The hyperbolic backfill: passive_capacity is its F_ult; R_f (default 0.7) and K_ur only its.
  has("stiffness = 1.5e8\nbackfill = \"hyperbolic\"\n", "missing: the hyperbolic backfill's passive capacity");
  has("stiffness = 1.5e8\nbackfill = \"elastoplastic\"\npassive_capacity = 1e6\nfailure_ratio = 0.7\n",
      "key 'abutments.failure_ratio'");
  has("stiffness = 1.5e8\nbackfill = \"hyperbolic\"\npassive_capacity = 1e6\nfailure_ratio = 1.2\n", "in (0, 1)");
  has("stiffness = 1.5e8\nbackfill = \"hyperbolic\"\npassive_capacity = 1e6\nbackfill_set = \"recovered\"\n",
      "keeps its set");
  has("backfill = \"hyperbolic\"\npassive_capacity = 1e6\n", "initial stiffness K_max");
  {
    const auto h = bp::io::parse_bridge(
        bridge_text("stiffness = 1.5e8\nbackfill = \"hyperbolic\"\npassive_capacity = 1e6\nunload_stiffness = 2e8\n"),
        "b.toml");
    EXPECT_EQ(*h.left.failure_ratio, 0.7);
    for (auto kind : {bp::model::ModelKind::kGapSpring, bp::model::ModelKind::kClassicalImpact,
                      bp::model::ModelKind::kEquivalentDamper}) {
      auto hb = h;
      hb.left.equivalent_damping_N_s_per_m = hb.right.equivalent_damping_N_s_per_m = 1e5;
      const auto m = bp::model::build_model(hb, kind);
      int hyperbolic = 0;
      for (const auto& g : m.gaps)
        if (g.hyperbolic()) {
          ++hyperbolic;
          EXPECT_EQ(g.unload_stiffness_N_per_m, 2e8);
        }
      EXPECT_EQ(hyperbolic, 2);
    }
  }
  // Per side, and into the model (every model) and the export: without `damage`.
  const std::string one_side =
      "stiffness = 1.5e8\nbackfill = \"elastoplastic\"\npassive_capacity = 1e6\n[abutments.left]\nbackfill_set = "
      "\"recovered\"\n";
  EXPECT_EQ(error_of(one_side), "");
  const auto b = bp::io::parse_bridge(bridge_text(one_side), "b.toml");
  EXPECT_TRUE(b.left.backfill_recovers);
  EXPECT_FALSE(b.right.backfill_recovers);
  for (auto kind : {bp::model::ModelKind::kGapSpring, bp::model::ModelKind::kClassicalImpact}) {
    const auto m = bp::model::build_model(b, kind);
    int recovering = 0;
    for (const auto& g : m.gaps) recovering += g.recovers && g.side == bp::model::Side::kLeft;
    EXPECT_EQ(recovering, 1);
  }
}

TEST(Backfill, ModelTwosFillWithACapacityNeverReachedIsTheLinearFill) {
  auto b = example_bridge();
  const auto g = synthetic_10s();
  const auto linear = bp::run::analyze(b, bp::model::ModelKind::kClassicalImpact, g, false);
  b.left.backfill = b.right.backfill = bp::model::BackfillLaw::kElastoplastic;
  b.left.passive_capacity_N = b.right.passive_capacity_N = 1e12;
  const auto strong = bp::run::analyze(b, bp::model::ModelKind::kClassicalImpact, g, false);
  ASSERT_EQ(strong.model.gaps.size(), 2u);
  EXPECT_EQ(strong.result.impacts_left + strong.result.impacts_right,
            linear.result.impacts_left + linear.result.impacts_right);
  EXPECT_NEAR(strong.result.deck_peak_abs_x_m, linear.result.deck_peak_abs_x_m, 1e-12);
  EXPECT_NEAR(strong.result.energy.deck_impact_loss_J, linear.result.energy.deck_impact_loss_J,
              1e-9 * linear.result.energy.deck_impact_loss_J);
  EXPECT_EQ(strong.result.energy.plastic_J, 0.0);
  // ... and one that is reached yields, keeps its set and balances.
  b.left.passive_capacity_N = b.right.passive_capacity_N = 2e6;
  const auto weak = bp::run::analyze(b, bp::model::ModelKind::kClassicalImpact, g, false);
  const auto p = bp::run::response(weak);
  EXPECT_GT(weak.result.energy.plastic_J, 0.0);
  EXPECT_LT(weak.result.balance_error_rel, 1e-9);  // (1.4e-10; the linear fill's on this record: 2.0e-10)
  EXPECT_LT(weak.result.balance_error_rel, 2.0 * linear.result.balance_error_rel);
  ASSERT_TRUE(p.right.backfill_set_m.has_value());
  EXPECT_GT(*p.right.backfill_set_m + *p.left.backfill_set_m, 0.0);
  EXPECT_LE(p.right.spring_N, 2e6);
}

TEST(Backfill, TheContactLawsRefuseAYieldingFill) {
  auto b = bp::io::parse_bridge(bridge_text("stiffness = 1.5e8\nimpact_stiffness = 2.5e9\n[abutments.right]\n"
                                            "backfill = \"elastoplastic\"\npassive_capacity = 2e6\n"),
                                "b.toml");
  try {
    bp::contact::analyze_contact(b, bp::contact::ContactLaw::kKelvinVoigt, synthetic_10s(), false, {});
    FAIL() << "a yielding fill ran with a contact law";
  } catch (const bp::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("b.toml:13: key 'abutments.right.backfill'"), std::string::npos) << m;
  }
}

TEST(Backfill, ModelsOneAndThreeYieldTheirFillAndBalance) {
  auto b = example_bridge();
  b.left.backfill = b.right.backfill = bp::model::BackfillLaw::kElastoplastic;
  b.left.passive_capacity_N = b.right.passive_capacity_N = 1.5e6;
  b.left.equivalent_damping_N_s_per_m = b.right.equivalent_damping_N_s_per_m = 2e6;
  for (auto kind : {bp::model::ModelKind::kGapSpring, bp::model::ModelKind::kEquivalentDamper}) {
    const auto a = bp::run::analyze(b, kind, synthetic_10s(), false);
    EXPECT_GT(a.result.energy.plastic_J, 0.0) << bp::model::model_name(kind);
    EXPECT_LT(a.result.balance_error_rel, 1e-10) << bp::model::model_name(kind);
    EXPECT_GT(a.result.kernel_steps, a.result.steps / 2);
  }
  b.damper = bp::model::DamperVariant::kCompressionOnly;
  EXPECT_THROW(bp::model::build_model(b, bp::model::ModelKind::kEquivalentDamper), bp::InputError);
}

}  // namespace

namespace {

TEST(Backfill, TheYieldingExampleBalancesAndSplitsItsPlasticWork) {
  // examples/yielding-overcrossing.toml: a bilinear bent and SDC 2.0 fills. Each model's
  // plastic work is the pier's and the fills' (P s each); the pier's is 0 where it stays
  // elastic, to rounding.
  const auto b = bp::io::load_bridge_file(std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/yielding-overcrossing.toml");
  for (auto kind : {bp::model::ModelKind::kGapSpring, bp::model::ModelKind::kClassicalImpact}) {
    const auto a = bp::run::analyze(b, kind, false);
    const auto p = bp::run::response(a);
    ASSERT_TRUE(p.pier_yield && p.left.backfill_plastic_work_J && p.right.backfill_plastic_work_J);
    const double total = a.result.energy.plastic_J;
    EXPECT_GT(total, 0.0);
    EXPECT_NEAR(p.pier_yield->plastic_work_J + *p.left.backfill_plastic_work_J + *p.right.backfill_plastic_work_J, total,
                1e-12 * total);
    if (!p.pier_yield->yielded) {
      EXPECT_NEAR(p.pier_yield->plastic_work_J, 0.0, 1e-9 * total);
    }
    EXPECT_LT(a.result.balance_error_rel, 1e-10) << bp::model::model_name(kind);
    BP_MEASURED("yielding example, %s: pier ductility %.4f, plastic work pier %.4g J, fills %.4g + %.4g J; balance %.2e",
                bp::model::model_name(kind), p.pier_yield->ductility, p.pier_yield->plastic_work_J,
                *p.left.backfill_plastic_work_J, *p.right.backfill_plastic_work_J, a.result.balance_error_rel);
  }
}

}  // namespace

namespace {

TEST(Backfill, TheHyperbolicFillIsExportedAsHyperbolicGapMaterialAndSaysItIsAFit) {
  const auto b = bp::io::parse_bridge(
      bridge_text("stiffness = 1.5e8\nbackfill = \"hyperbolic\"\npassive_capacity = 1e6\nunload_stiffness = 2e8\n"),
      "b.toml");
  bp::opensees::Options o;
  o.generator = "test";
  const std::string one = bp::opensees::script(b, bp::model::ModelKind::kGapSpring, bp::run::read_record(b), o);
  EXPECT_NE(one.find("uniaxialMaterial HyperbolicGapMaterial 3 150000000.0 200000000.0 0.7 -1000000.0 -0.025\n"),
            std::string::npos)
      << one;
  EXPECT_NE(one.find("its 14-segment fit, within"), std::string::npos);
  EXPECT_EQ(one.find("None in the model itself"), std::string::npos);
  // Model 2: the fills behind the abutment masses, gap 0, the right one from its node to the
  // ground (strain -x_R < 0 into the fill).
  const std::string two = bp::opensees::script(b, bp::model::ModelKind::kClassicalImpact, bp::run::read_record(b), o);
  std::size_t n = 0;
  for (std::size_t at = two.find("uniaxialMaterial HyperbolicGapMaterial"); at != std::string::npos;
       at = two.find("uniaxialMaterial HyperbolicGapMaterial", at + 1))
    ++n;
  EXPECT_EQ(n, 2u);
  EXPECT_NE(two.find("deformation = -x_R (< 0 into the fill)"), std::string::npos);
  // Model 3 with it: refused, as with any yielding fill (ViscoelasticGap does not yield).
  auto three = b;
  three.left.equivalent_damping_N_s_per_m = three.right.equivalent_damping_N_s_per_m = 1e5;
  EXPECT_THROW(bp::opensees::script(three, bp::model::ModelKind::kEquivalentDamper, bp::run::read_record(three), o),
               bp::InputError);
}

}  // namespace
