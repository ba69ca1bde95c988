// Model 3 (equivalent damper) and its calibration against model 2.

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "bridgepound/calibrate/calibrate.hpp"
#include "bridgepound/run/run.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
using bp::model::ModelKind;

TEST(Model3, ZeroDamperIsModel1ToTheLastDigit) {
  auto b = example_bridge();
  b.left.equivalent_damping_N_s_per_m = b.right.equivalent_damping_N_s_per_m = 0.0;
  const auto g = record_10s();
  for (auto variant : {bp::model::DamperVariant::kPlain, bp::model::DamperVariant::kCompressionOnly}) {
    b.damper = variant;
    const auto r1 = run(bp::model::build_model(b, ModelKind::kGapSpring), g, 0.005, true);
    const auto r3 = run(bp::model::build_model(b, ModelKind::kEquivalentDamper), g, 0.005, true);
    EXPECT_EQ(r1.deck_peak_abs_x_m, r3.deck_peak_abs_x_m);
    EXPECT_EQ(r1.deck_peak_time_s, r3.deck_peak_time_s);
    EXPECT_EQ(r1.final_deck_energy_J, r3.final_deck_energy_J);
    EXPECT_EQ(r1.energy.input_J, r3.energy.input_J);
    EXPECT_EQ(r1.energy.damping_J, r3.energy.damping_J);
    EXPECT_EQ(r3.energy.equivalent_damper_J, 0.0);
    EXPECT_EQ(r1.closures_left, r3.closures_left);
    EXPECT_EQ(r1.closures_right, r3.closures_right);
    ASSERT_EQ(r1.history.x_m.size(), r3.history.x_m.size());
    for (std::size_t i = 0; i < r1.history.x_m.size(); ++i) ASSERT_EQ(r1.history.x_m[i], r3.history.x_m[i]) << i;
    ASSERT_EQ(r1.events.size(), r3.events.size());
    for (std::size_t i = 0; i < r1.events.size(); ++i) EXPECT_EQ(r1.events[i].t_s, r3.events[i].t_s);
  }
}

TEST(Model3, DamperEnergyBalancesAndGrowsWithDamping) {
  auto b = example_bridge();
  const auto g = record_10s();
  double previous = 0.0;
  for (double c : {1e5, 1e6, 3e6}) {
    b.left.equivalent_damping_N_s_per_m = b.right.equivalent_damping_N_s_per_m = c;
    const auto r = run(bp::model::build_model(b, ModelKind::kEquivalentDamper), g, 0.002);
    EXPECT_GT(r.energy.equivalent_damper_J, previous);
    EXPECT_LT(r.balance_error_rel, 1e-3);
    previous = r.energy.equivalent_damper_J;
  }
}

/// A deck (no pier, no ground motion) thrown at the right abutment's spring and damper.
bp::model::Model thrown_deck(bool compression_only, double m, double k, double c, double gap, double v0) {
  bp::model::Model md;
  md.kind = ModelKind::kEquivalentDamper;
  md.masses = {{"deck", m}};
  md.gaps = {{0, bp::model::kGround, gap, k, c, compression_only, bp::model::Side::kRight}};
  md.initial_x_m = {0.0};
  md.initial_v_m_s = {v0};
  md.damper = compression_only ? bp::model::DamperVariant::kCompressionOnly : bp::model::DamperVariant::kPlain;
  return md;
}

TEST(Model3, CompressionOnlyDamperLetsGoWhenItsForceReachesZero) {
  // While engaged, u = x - g obeys m u'' + c u' + k u = 0 from u = 0, u' = v0:
  //   u = v0/wd e^(-z w t) sin(wd t). The compression-only damper lets go when
  // k u + c u' = 0 (still compressed, u > 0) and the deck then flies at constant speed.
  // The plain dashpot instead holds on until u = 0 and pulls on the way out.
  const double m = 8e5, k = 1.5e8, c = 4e6, gap = 0.01, v0 = 0.5;
  const double w = std::sqrt(k / m), z = c / (2 * std::sqrt(k * m)), wd = w * std::sqrt(1 - z * z);
  auto u = [&](double t) { return v0 / wd * std::exp(-z * w * t) * std::sin(wd * t); };
  auto ud = [&](double t) {
    return v0 * std::exp(-z * w * t) * (std::cos(wd * t) - z * w / wd * std::sin(wd * t));
  };
  double lo = 0.01 / wd, hi = 3.14159 / wd;  // k u + c u' > 0 at lo, < 0 at hi
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (k * u(mid) + c * ud(mid) > 0 ? lo : hi) = mid;
  }
  const double t_release = gap / v0 + lo, v_release = ud(lo);
  const auto r = run(thrown_deck(true, m, k, c, gap, v0), quiet(0.5, 0.01), 1e-5, true);
  ASSERT_GE(r.events.size(), 2u);
  EXPECT_EQ(r.events[1].kind, bp::integrate::EventKind::kOpen);
  EXPECT_NEAR(r.events[1].t_s, t_release, 1e-7);
  EXPECT_NEAR(r.history.v_m_s.back(), v_release, 1e-6 * v0);  // free flight afterwards
  EXPECT_GT(u(lo), 0.0);
  EXPECT_LT(r.balance_error_rel, 1e-6);
  // The damper took the deck's kinetic energy less what it keeps, spring energy included.
  EXPECT_NEAR(r.energy.equivalent_damper_J, 0.5 * m * (v0 * v0 - v_release * v_release), 1e-5 * m * v0 * v0);

  const auto plain = run(thrown_deck(false, m, k, c, gap, v0), quiet(0.5, 0.01), 1e-5, true);
  EXPECT_GT(plain.events[1].t_s, t_release);                        // holds on longer
  EXPECT_LT(std::abs(plain.history.v_m_s.back()), std::abs(v_release));  // and pulls
}

class Calibration : public ::testing::TestWithParam<double> {};

TEST_P(Calibration, DamperTakesTheDecksImpactLossUnderElCentro) {
  auto b = example_bridge();
  b.left.restitution = b.right.restitution = GetParam();
  b.analysis.dt_s = 0.005;
  BP_EL_CENTRO_OR_SKIP(g);
  const auto c = bp::calibrate::calibrate(b, g);
  ASSERT_TRUE(c.reached);
  EXPECT_GT(c.target_deck_loss_J, 0.0);
  BP_MEASURED("El Centro e %.1f: c_eq %.4g N s/m, zeta %.2f %% (deck on abutment), %.2f %% (pier), %.2f %% "
              "(pier+abutment); L2 %.6g J, |L3-L2|/L2 %.1e; %zu root(s); %d model-3 runs; peak ratio %.3f",
              GetParam(), c.c_eq_N_s_per_m, 100 * c.zeta_deck_on_abutment, 100 * c.zeta_deck_on_pier,
              100 * c.zeta_deck_on_pier_and_abutment, c.target_deck_loss_J,
              std::abs(c.achieved_deck_loss_J - c.target_deck_loss_J) / c.target_deck_loss_J, c.roots.size(),
              c.model3_runs, c.agreement.peak_ratio);
  EXPECT_LT(std::abs(c.achieved_deck_loss_J - c.target_deck_loss_J) / c.target_deck_loss_J, 1e-6);
  EXPECT_EQ(c.c_eq_N_s_per_m, c.roots.front());
  for (std::size_t i = 1; i < c.roots.size(); ++i) EXPECT_LT(c.roots[i - 1], c.roots[i]);
  const double zeta = c.c_eq_N_s_per_m / (2.0 * std::sqrt(b.right.stiffness_N_per_m * b.deck_mass_kg));
  EXPECT_DOUBLE_EQ(c.zeta_deck_on_abutment, zeta);
  EXPECT_DOUBLE_EQ(c.zeta_deck_on_pier, c.c_eq_N_s_per_m / (2.0 * std::sqrt(b.pier_stiffness_N_per_m * b.deck_mass_kg)));
  EXPECT_DOUBLE_EQ(c.zeta_deck_on_pier_and_abutment,
                   c.c_eq_N_s_per_m /
                       (2.0 * std::sqrt((b.pier_stiffness_N_per_m + b.right.stiffness_N_per_m) * b.deck_mass_kg)));
  // (The root choice among several: OfSeveralRootsTheSmallestIsChosen...; the agreement
  // measures: TheAgreementMeasuresAreThoseOfTheHistories.)
}

INSTANTIATE_TEST_SUITE_P(Restitution, Calibration, ::testing::Values(0.4, 0.6, 0.7, 0.8),
                         [](const auto& info) { return std::string("e").append(std::to_string(static_cast<int>(info.param * 10))); });

TEST(CalibrationSynthetic, ReachedOrHonestlyUnreached) {
  // Under builtin:synthetic the example bridge's deck loses so much to the impacts at
  // e = 0.6 that no plain damper active only while the gap is closed takes as much
  // (docs/validation.md); the others are reached (exact integrator, the default).
  const auto g = synthetic_10s();
  for (double e : {0.4, 0.6, 0.7, 0.8}) {
    auto b = example_bridge();
    b.left.restitution = b.right.restitution = e;
    b.analysis.dt_s = 0.005;
    const auto c = bp::calibrate::calibrate(b, g);
    const double rel = std::abs(c.achieved_deck_loss_J - c.target_deck_loss_J) / c.target_deck_loss_J;
    BP_MEASURED("synthetic e %.1f: %s, c_eq %.4g N s/m, zeta %.2f %%, L2 %.6g J, |L3-L2|/L2 %.1e", e,
                c.reached ? "reached" : "NOT reached", c.c_eq_N_s_per_m, 100 * c.zeta_deck_on_abutment,
                c.target_deck_loss_J, rel);
    EXPECT_EQ(c.reached, e != 0.6) << e;
    if (c.reached) {
      EXPECT_LT(rel, 1e-6) << e;
    } else {
      EXPECT_TRUE(c.roots.empty()) << e;
      // The closest value is reported: no scanned point comes closer.
      for (const auto& p : c.scan)
        EXPECT_GE(std::abs(p.deck_loss_J - c.target_deck_loss_J) + 1e-9 * c.target_deck_loss_J,
                  std::abs(c.achieved_deck_loss_J - c.target_deck_loss_J)) << e;
    }
  }
}

TEST(Calibration, EquivalentDampingGrowsAsRestitutionFalls) {
  // The source study's finding, under its record (the first 10 s of El Centro) with the
  // converged integrator. (Under builtin:synthetic it does not hold: zeta(0.4) < zeta(0.7),
  // CalibrationSynthetic below; a property of that record, not of the method.)
  const auto g = el_centro_10s();
  if (!g) GTEST_SKIP() << "El Centro record absent (" << BRIDGEPOUND_SHARED_MOTIONS << "): skipped";
  double zeta[2];
  int i = 0;
  for (double e : {0.7, 0.4}) {
    auto b = example_bridge();
    b.left.restitution = b.right.restitution = e;
    b.analysis.dt_s = 0.005;
    const auto c = bp::calibrate::calibrate(b, *g);
    ASSERT_TRUE(c.reached) << e;
    zeta[i++] = c.zeta_deck_on_abutment;
  }
  BP_MEASURED("El Centro, exact integrator: zeta(0.7) = %.2f %%, zeta(0.4) = %.2f %%", 100 * zeta[0], 100 * zeta[1]);
  EXPECT_GT(zeta[1], 2.0 * zeta[0]);
}

TEST(Calibration, UnreachableTargetIsFlaggedWithTheClosestValue) {
  auto b = example_bridge();
  b.analysis.dt_s = 0.005;
  bp::calibrate::Settings s;
  s.zeta_min = 1e-5;
  s.zeta_max = 1e-3;  // far too small a damper to take the impact loss
  const auto c = bp::calibrate::calibrate(b, record_10s(), s);
  EXPECT_FALSE(c.reached);
  EXPECT_TRUE(c.roots.empty());
  EXPECT_LT(c.achieved_deck_loss_J, c.target_deck_loss_J);
  // L3 rises with c in this range, so the closest is the top of the range.
  EXPECT_NEAR(c.c_eq_N_s_per_m, c.c_max_N_s_per_m, 1e-6 * c.c_max_N_s_per_m);
}

TEST(Calibration, NoImpactsNeedNoDamper) {
  auto b = example_bridge();
  b.left.gap_m = b.right.gap_m = 1.0;
  for (const int jobs : {1, 2}) {
    bp::calibrate::Settings s;
    s.jobs = jobs;
    const auto c = bp::calibrate::calibrate(b, record_10s(), s);
    EXPECT_TRUE(c.reached);
    EXPECT_EQ(c.c_eq_N_s_per_m, 0.0);
    EXPECT_EQ(c.target_deck_loss_J, 0.0);
    // On two threads the scan ran beside the model-2 run, and is not used or counted.
    EXPECT_TRUE(c.scan.empty()) << jobs;
    EXPECT_EQ(c.model3_runs, 1) << jobs;
  }
}

TEST(Calibration, ThreadsChangeNothing) {
  // On more threads the model-2 run and the scan run side by side: the same calibration.
  auto b = example_bridge();
  b.analysis.dt_s = 0.005;
  const auto g = record_10s();
  bp::calibrate::Settings s;
  const auto one = bp::calibrate::calibrate(b, g, s);
  for (const int jobs : {2, 3}) {
    s.jobs = jobs;
    const auto c = bp::calibrate::calibrate(b, g, s);
    EXPECT_EQ(c.c_eq_N_s_per_m, one.c_eq_N_s_per_m) << jobs;
    EXPECT_EQ(c.roots, one.roots) << jobs;
    EXPECT_EQ(c.model3_runs, one.model3_runs) << jobs;
    EXPECT_EQ(c.target_deck_loss_J, one.target_deck_loss_J) << jobs;
    ASSERT_EQ(c.scan.size(), one.scan.size()) << jobs;
    for (std::size_t i = 0; i < c.scan.size(); ++i) EXPECT_EQ(c.scan[i].deck_loss_J, one.scan[i].deck_loss_J);
    EXPECT_EQ(c.model2.result.history.x_m, one.model2.result.history.x_m) << jobs;
  }
}

}  // namespace

namespace {

// find_roots on functions with known roots: what the calibration's bracketing promises.
std::vector<double> scan(double a, double b, int n) {
  std::vector<double> s(n);
  for (int i = 0; i < n; ++i) s[i] = a + (b - a) * i / (n - 1);
  return s;
}

TEST(FindRoots, EverySignChangeOfASmoothFunction) {
  auto f = [](double x) { return std::sin(x); };
  auto s = scan(0.5, 10.0, 13);
  std::vector<double> fs;
  for (double x : s) fs.push_back(f(x));
  const auto roots = bp::calibrate::find_roots(f, s, fs, 1e-12);
  ASSERT_EQ(roots.size(), 3u);
  for (int k = 1; k <= 3; ++k) EXPECT_NEAR(roots[k - 1], k * std::numbers::pi, 1e-12);
}

TEST(FindRoots, APairHiddenBetweenTwoScannedPointsIsFound) {
  // A narrow bump above zero between the scan's points 5 and 6 (roots 5.3 -+ 0.213): no
  // sign change at the points, but the sampled maximum (below zero) is refined and crosses.
  auto f = [](double x) { return -0.5 + 0.6 * std::exp(-4.0 * (x - 5.3) * (x - 5.3)); };
  auto s = scan(0.0, 12.0, 13);  // points at 0, 1, ..., 12
  std::vector<double> fs;
  for (double x : s) fs.push_back(f(x));
  for (double v : fs) ASSERT_LT(v, 0.0) << "the scan alone must see no sign change";
  const auto roots = bp::calibrate::find_roots(f, s, fs, 1e-12);
  ASSERT_EQ(roots.size(), 2u);
  for (double r : roots) EXPECT_NEAR(f(r), 0.0, 1e-12);
  EXPECT_LT(roots[0], 5.3);
  EXPECT_GT(roots[1], 5.3);
  EXPECT_EQ(s.size(), 14u) << "the refined maximum joins the scan";
}

TEST(FindRoots, AJumpAcrossZeroIsNotARoot) {
  auto f = [](double x) { return x < 2.5 ? -1.0 - 0.1 * x : 1.0 + 0.1 * x; };
  auto s = scan(0.0, 5.0, 13);
  std::vector<double> fs;
  for (double x : s) fs.push_back(f(x));
  EXPECT_TRUE(bp::calibrate::find_roots(f, s, fs, 1e-9).empty());
}

}  // namespace

TEST(Calibration, TheDefaultsGiveTheConvergedDamperToOnePercent) {
  // The example bridge as a user runs it (the exact integrator at the file's dt of 0.005 s)
  // against the exact integrator at a quarter of that, under both of the paper's records.
  const auto ec = el_centro_10s();
  const std::string wh_path = shared_motion("whittier-1987-bell-gardens-jaboneria-207.at2");
  if (!ec || !std::filesystem::exists(wh_path)) GTEST_SKIP() << "shared records absent: skipped";
  bp::motion::MotionRequest q;
  q.source = wh_path;
  const auto wh = bp::motion::read_motion(q);
  for (const auto* g : {&*ec, &wh})
    for (double e : {0.4, 0.6, 0.8}) {
      auto b = example_bridge();  // (its AnalysisSpec: the defaults)
      b.left.restitution = b.right.restitution = e;
      b.analysis.dt_s = 0.005;
      ASSERT_EQ(b.analysis.integrator, bp::model::IntegratorKind::kExact);
      const auto user = bp::calibrate::calibrate(b, *g);
      b.analysis.dt_s = 0.00125;
      const auto fine = bp::calibrate::calibrate(b, *g);
      SCOPED_TRACE(g->source + fmt::format(", e = {}", e));
      ASSERT_EQ(user.reached, fine.reached);
      const double d = std::abs(user.c_eq_N_s_per_m - fine.c_eq_N_s_per_m) / fine.c_eq_N_s_per_m;
      BP_MEASURED("%s e %.1f: c_eq %.6g (dt 0.005) and %.6g (dt 0.00125) N s/m, %.1e apart%s", g->description.c_str(), e,
                  user.c_eq_N_s_per_m, fine.c_eq_N_s_per_m, d, user.reached ? "" : " (both unreached)");
      if (user.reached) {
        EXPECT_LT(d, 0.01);
      }
      EXPECT_FALSE(user.step_check.done) << "the exact integrator needs no check";
    }
}

TEST(Calibration, AnIntegratorThatIsNotExactIsCheckedAtHalfTheStep) {
  const auto g = el_centro_10s();
  if (!g) GTEST_SKIP() << "El Centro record absent: skipped";
  auto b = example_bridge();
  b.left.restitution = b.right.restitution = 0.8;
  b.analysis.integrator = bp::model::IntegratorKind::kWilsonTheta;
  b.analysis.dt_s = 0.005;
  const auto c = bp::calibrate::calibrate(b, *g);
  ASSERT_TRUE(c.step_check.done);
  EXPECT_EQ(c.step_check.dt_s, 0.0025);
  auto half = b;
  half.analysis.dt_s = 0.0025;
  bp::calibrate::Settings once;
  once.step_check = false;
  EXPECT_EQ(c.step_check.c_eq_N_s_per_m, bp::calibrate::calibrate(half, *g, once).c_eq_N_s_per_m);
  // Wilson at dt 0.005 is not converged here (3.3e6 against 1.40e6 with the exact integrator).
  EXPECT_GT(c.step_check.change_rel, bp::calibrate::kStepCheckTolerance);
  EXPECT_FALSE(c.step_check.converged);
  BP_MEASURED("Wilson, e 0.8: c_eq %.4g N s/m at dt 0.005, %.4g at 0.0025 (%.0f %% apart)", c.c_eq_N_s_per_m,
              c.step_check.c_eq_N_s_per_m, 100 * c.step_check.change_rel);
  // The certainty of the chosen root: the slope by central differences agrees with a
  // wider one, and a 1 % larger target asks for 0.01 L2 / (c slope).
  EXPECT_TRUE(c.certainty.smooth);
  EXPECT_NEAR(c.certainty.c_change_per_percent_target,
              0.01 * c.target_deck_loss_J / (c.c_eq_N_s_per_m * c.certainty.slope_J_per_N_s_m), 1e-12);
  // ... and the slope is L3's: a wider central difference by two more model-3 runs.
  auto l3 = [&](double cc) {
    auto m3 = b;
    for (auto* a : {&m3.left, &m3.right}) a->equivalent_damping_N_s_per_m = cc;
    return bp::run::analyze(m3, bp::model::ModelKind::kEquivalentDamper, *g, false).result.energy.equivalent_damper_J;
  };
  const double up = 1.01 * c.c_eq_N_s_per_m, down = c.c_eq_N_s_per_m / 1.01;
  const double wide = (l3(up) - l3(down)) / (up - down);
  EXPECT_NEAR(c.certainty.slope_J_per_N_s_m, wide, 0.05 * std::abs(wide));
}

TEST(Calibration, OfSeveralRootsTheSmallestIsChosenAndEachIsARoot) {
  // The paper's undamped bridge at e = 0.7 under El Centro: L3(c) crosses L2 several times.
  BP_EL_CENTRO_OR_SKIP(g);
  auto b = example_bridge();
  b.pier_damping_ratio.reset();
  b.left.restitution = b.right.restitution = 0.7;
  b.analysis.dt_s = 0.005;
  const auto c = bp::calibrate::calibrate(b, g);
  ASSERT_TRUE(c.reached);
  ASSERT_GE(c.roots.size(), 2u) << "the case must have more than one root";
  EXPECT_EQ(c.c_eq_N_s_per_m, c.roots.front());
  for (std::size_t i = 1; i < c.roots.size(); ++i) EXPECT_LT(c.roots[i - 1], c.roots[i]);
  // Each is a root: model 3 at it takes L2 (a fresh run, not the calibration's own).
  for (const double root : c.roots) {
    auto m3 = b;
    for (auto* a : {&m3.left, &m3.right}) a->equivalent_damping_N_s_per_m = root;
    const double l3 = bp::run::analyze(m3, bp::model::ModelKind::kEquivalentDamper, g, false).result.energy.equivalent_damper_J;
    EXPECT_NEAR(l3, c.target_deck_loss_J, 1e-8 * c.target_deck_loss_J) << root;
  }
  BP_MEASURED("undamped bridge, e 0.7, El Centro: %zu roots, from %.4g to %.4g N s/m", c.roots.size(), c.roots.front(),
              c.roots.back());
}

TEST(Calibration, TheAgreementMeasuresAreThoseOfTheHistories) {
  // Pearson's coefficient and the rms difference, computed here from the two histories.
  BP_EL_CENTRO_OR_SKIP(g);
  auto b = example_bridge();
  b.analysis.dt_s = 0.005;
  const auto c = bp::calibrate::calibrate(b, g);
  const auto& h2 = c.model2.result.history;
  const auto& h3 = c.model3.result.history;
  ASSERT_EQ(h2.t_s.size(), h3.t_s.size());
  const std::size_t n = h2.t_s.size();
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < n; ++i) ma += h2.x_m[i * h2.dof + 1], mb += h3.x_m[i * h3.dof];
  ma /= static_cast<double>(n), mb /= static_cast<double>(n);
  double sab = 0, saa = 0, sbb = 0, d2 = 0, a2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = h2.x_m[i * h2.dof + 1], bb = h3.x_m[i * h3.dof];
    sab += (a - ma) * (bb - mb), saa += (a - ma) * (a - ma), sbb += (bb - mb) * (bb - mb);
    d2 += (bb - a) * (bb - a), a2 += a * a;
  }
  EXPECT_NEAR(c.agreement.correlation, sab / std::sqrt(saa * sbb), 1e-12);
  EXPECT_NEAR(c.agreement.rms_error_rel, std::sqrt(d2 / a2), 1e-12);
  EXPECT_NEAR(c.agreement.peak_ratio, c.model3.result.deck_peak_abs_x_m / c.model2.result.deck_peak_abs_x_m, 1e-15);
}
