// Contact laws of model 2 (issue 9): each law's damping formula against the values of its
// source, one collision of two free masses against the closed forms (linear and Hertz
// contact durations, Kelvin-Voigt's restitution with and without tension), momentum and the
// energy ledger in every law, the effective restitution each author's formula promises,
// independence of speed and stiffness, tolerance control, and convergence to the classical
// law as the stiffness grows.

#include <boost/math/special_functions/beta.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "bridgepound/contact/analysis.hpp"
#include "bridgepound/contact/compare.hpp"
#include "bridgepound/contact/contact.hpp"
#include "bridgepound/contact/simulate_contact.hpp"
#include "bridgepound/core/error.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
namespace ct = bridgepound::contact;
using ct::ContactLaw;

constexpr double kPi = std::numbers::pi;
constexpr double kMd = 8.0e5, kMa = 2.0e5, kMeff = kMd * kMa / (kMd + kMa);
constexpr double kK = 2.5e9;     // N/m
constexpr double kKh = 2.75e10;  // N/m^1.5

double stiffness_for(ContactLaw law) { return ct::is_hertzian(law) ? kKh : kK; }

bp::model::BridgeSpec contact_bridge(double e = 0.6) {
  auto b = example_bridge();
  b.left.restitution = b.right.restitution = e;
  b.left.impact_stiffness_N_per_m = b.right.impact_stiffness_N_per_m = kK;
  b.left.hertz_stiffness_N_per_m1_5 = b.right.hertz_stiffness_N_per_m1_5 = kKh;
  return b;
}

// ---- the formulas, against the values their sources give (literature.md 1.3, 1.6, 8) ----

TEST(ContactFormulas, KelvinVoigtDampingRatioIsAnagnostopoulos) {
  EXPECT_NEAR(ct::kelvin_voigt_damping_ratio(0.5), 0.2155, 5e-5);
  EXPECT_NEAR(ct::kelvin_voigt_damping_ratio(0.6), 0.1605, 5e-5);
  EXPECT_NEAR(ct::kelvin_voigt_damping_ratio(0.7), 0.1128, 5e-5);
  EXPECT_NEAR(ct::kelvin_voigt_damping_ratio(0.8), 0.0709, 5e-5);
  EXPECT_EQ(ct::kelvin_voigt_damping_ratio(1.0), 0.0);
  EXPECT_EQ(ct::kelvin_voigt_damping_ratio(0.0), 1.0);
}

TEST(ContactFormulas, JankowskiDampingRatio) {
  EXPECT_NEAR(ct::jankowski_damping_ratio(0.5), 0.682, 5e-4);
  EXPECT_NEAR(ct::jankowski_damping_ratio(0.6), 0.459, 5e-4);
  EXPECT_NEAR(ct::jankowski_damping_ratio(0.7), 0.298, 5e-4);
  EXPECT_NEAR(ct::jankowski_damping_ratio(0.8), 0.175, 5e-4);
  EXPECT_NEAR(ct::jankowski_damping_ratio(1.0), 0.0, 1e-15);
}

TEST(ContactFormulas, HertzdampCoefficients) {
  EXPECT_DOUBLE_EQ(ct::hertzdamp_ye_coefficient(0.6), 8.0 * 0.4 / 3.0);
  EXPECT_DOUBLE_EQ(ct::hertzdamp_md2006_coefficient(0.6), 0.75 * 0.64);
}

TEST(ContactFormulas, ForceOnlyInCompression) {
  bp::model::Model m;
  m.masses = {{"deck", kMd}, {"abut_right", kMa}};
  const bp::model::ImpactPair pair{0, 1, 0.0, 0.4, bp::model::Side::kRight};
  for (ContactLaw law : ct::kAllContactLaws) {
    if (law == ContactLaw::kClassical) continue;
    const auto el = ct::make_element(law, pair, m, stiffness_for(law));
    // At a small penetration moving apart fast, the damped formulas are tensile; the law's
    // loaded branch says so, and the integrator switches to the clipped branch there.
    const auto f = ct::contact_force(el, ct::Phase::kLoaded, 1e-5, -2.0, 1.0);
    if (el.can_clip()) {
      EXPECT_LT(f.total_N, 0.0) << ct::contact_law_name(law);
      EXPECT_EQ(ct::contact_force(el, ct::Phase::kClipped, 1e-5, -2.0, 1.0).total_N, 0.0);
    } else if (law == ContactLaw::kJankowski) {
      EXPECT_GE(ct::contact_force(el, ct::Phase::kRestitution, 1e-5, -2.0, 1.0).total_N, 0.0);
    } else {
      EXPECT_GT(f.total_N, 0.0) << ct::contact_law_name(law);
    }
    EXPECT_EQ(ct::contact_force(el, ct::Phase::kOpen, 1e-3, 1.0, 1.0).total_N, 0.0);
  }
}

TEST(ContactFormulas, ParseEveryNameAndRejectOthers) {
  for (ContactLaw law : ct::kAllContactLaws) EXPECT_EQ(ct::parse_contact_law(ct::contact_law_name(law)), law);
  try {
    ct::parse_contact_law("hunt-crossley");
    FAIL() << "accepted an unknown law";
  } catch (const bp::InputError& e) {
    EXPECT_EQ(e.info().key, "--contact");
    EXPECT_EQ(e.info().value, "hunt-crossley");
  }
}

// ---- one collision of two free masses ----

TEST(ContactCollision, LinearSpringIsElasticWithDurationPiSqrtMOverK) {
  const auto r = ct::single_collision(ContactLaw::kLinear, kMd, kMa, 0.6, kK);
  EXPECT_NEAR(r.e_effective, 1.0, 1e-8);
  EXPECT_NEAR(r.duration_s / (kPi * std::sqrt(kMeff / kK)), 1.0, 1e-9);
  EXPECT_NEAR(r.max_penetration_m / (1.0 * std::sqrt(kMeff / kK)), 1.0, 1e-3);  // sampled at steps
  BP_MEASURED("linear: e_eff - 1 = %.2e, duration %.9f s against pi sqrt(m/k) = %.9f s", r.e_effective - 1.0,
              r.duration_s, kPi * std::sqrt(kMeff / kK));
}

TEST(ContactCollision, HertzIsElasticWithTheHertzDuration) {
  const double v0 = 1.0;
  const auto r = ct::single_collision(ContactLaw::kHertz, kMd, kMa, 0.6, kKh, v0);
  // delta_m^(5/2) = 5 m v0^2 / (4 k); t = 2 (delta_m/v0) int_0^1 dx / sqrt(1 - x^(5/2))
  //   = (4/5) B(2/5, 1/2) delta_m / v0 = 2.9432 delta_m / v0.
  const double dm = std::pow(5.0 * kMeff * v0 * v0 / (4.0 * kKh), 0.4);
  const double tc = 0.8 * boost::math::beta(0.4, 0.5) * dm / v0;
  EXPECT_NEAR(0.8 * boost::math::beta(0.4, 0.5), 2.9432, 1e-4);
  EXPECT_NEAR(r.e_effective, 1.0, 1e-8);
  EXPECT_NEAR(r.duration_s / tc, 1.0, 1e-8);
  EXPECT_NEAR(r.max_penetration_m / dm, 1.0, 1e-3);
  BP_MEASURED("hertz: e_eff - 1 = %.2e, duration %.9f s against 2.9432 delta_m/v0 = %.9f s", r.e_effective - 1.0,
              r.duration_s, tc);
}

class KelvinVoigt : public ::testing::TestWithParam<double> {};

TEST_P(KelvinVoigt, WithTensionGivesExactlyTheEItWasGiven) {
  const double e = GetParam();
  const auto r = ct::single_collision(ContactLaw::kKelvinVoigt, kMd, kMa, e, kK, 1.0, true);
  const double xi = ct::kelvin_voigt_damping_ratio(e);
  // delta = (v0/wd) exp(-xi w t) sin(wd t): back to 0 at pi/wd with speed v0 exp(-xi pi / sqrt(1 - xi^2)) = e v0.
  EXPECT_NEAR(r.e_effective, e, 1e-8);
  EXPECT_NEAR(r.duration_s / (kPi / (std::sqrt(kK / kMeff) * std::sqrt(1 - xi * xi))), 1.0, 1e-9);
}

TEST_P(KelvinVoigt, ClippedLetsGoEarlyAndKeepsMoreThanE) {
  const double e = GetParam();
  const auto r = ct::single_collision(ContactLaw::kKelvinVoigt, kMd, kMa, e, kK);
  // Clipped at k delta + c delta' = 0: tan(wd t) = -2 xi r / (1 - 2 xi^2), r = sqrt(1 - xi^2),
  // where cos(wd t) = 2 xi^2 - 1, and delta'/v0 = -exp(-xi wd t / r) there:
  // e_eff = exp(-(xi / r) arccos(2 xi^2 - 1)) (docs/theory.md 14).
  const double xi = ct::kelvin_voigt_damping_ratio(e), rr = std::sqrt(1 - xi * xi);
  const double expected = std::exp(-xi / rr * std::acos(2 * xi * xi - 1));
  EXPECT_NEAR(r.e_effective, expected, 1e-8);
  EXPECT_GT(r.e_effective, e + 0.005);
  BP_MEASURED("kelvin-voigt clipped, e = %.1f: e_eff = %.4f (closed form %.4f)", e, r.e_effective, expected);
}

INSTANTIATE_TEST_SUITE_P(Restitution, KelvinVoigt, ::testing::Values(0.4, 0.6, 0.8),
                         [](const auto& info) { return "e" + std::to_string(static_cast<int>(info.param * 10)); });

TEST(ContactCollision, KelvinVoigtBiasGrowsAsEFalls) {
  double prev = 0.0;
  for (double e : {0.8, 0.6, 0.4, 0.2}) {
    const double bias = ct::single_collision(ContactLaw::kKelvinVoigt, kMd, kMa, e, kK).e_effective - e;
    EXPECT_GT(bias, prev) << e;
    prev = bias;
  }
}

class EveryLaw : public ::testing::TestWithParam<ContactLaw> {};

std::string law_test_name(const ::testing::TestParamInfo<ContactLaw>& info) {
  std::string s = ct::contact_law_name(info.param);
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}

TEST_P(EveryLaw, MomentumAndEnergyOfOneCollision) {
  const ContactLaw law = GetParam();
  for (double e : {0.4, 0.6, 0.8}) {
    const auto r = ct::single_collision(law, kMd, kMa, e, stiffness_for(law));
    EXPECT_LT(r.momentum_error_rel, 1e-12) << e;
    EXPECT_LT(r.energy_error_rel, 1e-8) << e;
  }
}

TEST_P(EveryLaw, EffectiveRestitutionIndependentOfSpeedAndStiffness) {
  const ContactLaw law = GetParam();
  const double k = stiffness_for(law);
  const double base = ct::single_collision(law, kMd, kMa, 0.6, k, 1.0).e_effective;
  EXPECT_NEAR(ct::single_collision(law, kMd, kMa, 0.6, k, 0.05).e_effective, base, 1e-7);
  EXPECT_NEAR(ct::single_collision(law, kMd, kMa, 0.6, 100.0 * k, 1.0).e_effective, base, 1e-7);
}

TEST_P(EveryLaw, EnergyBalanceClosesUnderARecord) {
  const ContactLaw law = GetParam();
  const auto a = ct::analyze_contact(contact_bridge(), law, record_10s(), false);
  const auto& r = a.base.result;
  EXPECT_GT(r.impacts_left + r.impacts_right, 5);
  if (law == ContactLaw::kClassical) {
    EXPECT_LT(r.balance_error_rel, 5e-2);  // Wilson theta at the record's dt: its own level (validation.md)
  } else {
    EXPECT_LT(r.balance_error_rel, 1e-7);
    // The ledger's parts: contact damping is zero for the elastic laws and positive otherwise.
    if (law == ContactLaw::kLinear || law == ContactLaw::kHertz) EXPECT_NEAR(r.energy.impact_dissipated_J, 0.0, 1e-6);
    else EXPECT_GT(r.energy.impact_dissipated_J, 0.0);
    double sum = 0.0;
    for (const auto& ev : r.events) sum += ev.dissipated_J;
    EXPECT_NEAR(sum, r.energy.impact_dissipated_J, 1e-9 * std::max(1.0, r.energy.input_J));
  }
  BP_MEASURED("%s: balance_error_rel %.2e, %d contacts, %ld steps, %.1f ms", ct::contact_law_name(law),
              r.balance_error_rel, r.impacts_left + r.impacts_right, a.accepted_steps, 1e3 * a.wall_time_s);
}

INSTANTIATE_TEST_SUITE_P(Laws, EveryLaw, ::testing::ValuesIn(ct::kAllContactLaws), law_test_name);

TEST(ContactCollision, WhatEachAuthorsFormulaPromises) {
  for (double e : {0.4, 0.6, 0.8}) {
    auto eff = [&](ContactLaw law) { return ct::single_collision(law, kMd, kMa, e, stiffness_for(law)).e_effective; };
    EXPECT_NEAR(eff(ContactLaw::kClassical), e, 1e-12);
    // Jankowski's xi(e) was fitted to reproduce e: within 0.01.
    EXPECT_NEAR(eff(ContactLaw::kJankowski), e, 0.01) << e;
    // Ye, Li and Zhu's xi_bar: within 0.04, on the side of more dissipation.
    EXPECT_NEAR(eff(ContactLaw::kHertzdamp), e, 0.04) << e;
    EXPECT_LT(eff(ContactLaw::kHertzdamp), e);
    // Muthukumar and DesRoches' original (Lankarani-Nikravesh, for e near 1) keeps far too much.
    EXPECT_GT(eff(ContactLaw::kHertzdampMd2006), e + 0.04) << e;
    BP_MEASURED("e = %.1f: kelvin-voigt %.3f, hertzdamp %.3f, hertzdamp-md2006 %.3f, jankowski %.3f", e,
                eff(ContactLaw::kKelvinVoigt), eff(ContactLaw::kHertzdamp), eff(ContactLaw::kHertzdampMd2006),
                eff(ContactLaw::kJankowski));
  }
}

TEST(ContactIntegrator, ErrorFollowsTheTolerance) {
  // Kelvin-Voigt with tension has an exact e: the error falls as rtol does.
  double prev = 1.0;
  for (double rtol : {1e-6, 1e-8, 1e-10}) {
    ct::ContactSettings s;
    s.rtol = rtol;
    const auto r = ct::single_collision(ContactLaw::kKelvinVoigt, kMd, kMa, 0.6, kK, 1.0, true, s);
    const double err = std::abs(r.e_effective - 0.6);
    EXPECT_LT(err, 100 * rtol) << rtol;
    EXPECT_LT(err, prev) << rtol;
    prev = err;
  }
}

TEST(ContactIntegrator, TheTwoRightAnswersAgreeAcrossTolerances) {
  // Under a record the response at rtol 1e-8 and 1e-11 agree far below the differences
  // between laws.
  for (ContactLaw law : {ContactLaw::kKelvinVoigt, ContactLaw::kHertzdamp, ContactLaw::kJankowski}) {
    ct::ContactSettings lo, hi;
    lo.rtol = 1e-8, hi.rtol = 1e-11;
    const auto a = ct::analyze_contact(contact_bridge(), law, record_10s(), false, lo);
    const auto b = ct::analyze_contact(contact_bridge(), law, record_10s(), false, hi);
    EXPECT_NEAR(a.base.result.deck_peak_abs_x_m, b.base.result.deck_peak_abs_x_m, 1e-6) << ct::contact_law_name(law);
    EXPECT_EQ(a.base.result.impacts_left + a.base.result.impacts_right,
              b.base.result.impacts_left + b.base.result.impacts_right);
  }
}

TEST(ContactIntegrator, PersistentContactRunsToTheEnd) {
  // No gap, low e, a strong slow push: the deck leans on the abutment for long stretches.
  auto b = contact_bridge(0.1);
  b.left.gap_m = b.right.gap_m = 0.0;
  const auto g = sine(4.0, 0.7, 6.0, 0.01);
  for (ContactLaw law : {ContactLaw::kKelvinVoigt, ContactLaw::kHertzdamp, ContactLaw::kJankowski, ContactLaw::kLinear}) {
    const auto a = ct::analyze_contact(b, law, g, true);
    EXPECT_LT(a.base.result.balance_error_rel, 1e-7) << ct::contact_law_name(law);
    EXPECT_LT(a.accepted_steps, 200000);
    double longest = 0.0;
    for (const auto& ep : a.episodes) longest = std::max(longest, ep.t_end_s - ep.t_begin_s);
    EXPECT_GT(longest, 0.1) << ct::contact_law_name(law);  // far longer than one bounce (25 ms)
  }
}

TEST(ContactIntegrator, NoGapCrossedBeyondTheContactForce) {
  // Every history row: penetration only where a contact episode is open (positions are
  // consistent with the episodes the integrator reported).
  const auto a = ct::analyze_contact(contact_bridge(), ContactLaw::kKelvinVoigt, record_10s(), true);
  const auto& h = a.base.result.history;
  for (std::size_t i = 0; i < h.t_s.size(); ++i) {
    const double* x = &h.x_m[i * 3];
    const double dr = x[1] - x[2] - 0.025;
    if (dr <= 1e-12) continue;
    bool open = false;
    for (const auto& ep : a.episodes)
      open = open || (ep.side == bp::model::Side::kRight && ep.t_begin_s <= h.t_s[i] && h.t_s[i] <= ep.t_end_s);
    EXPECT_TRUE(open) << "penetration " << dr << " at t = " << h.t_s[i];
  }
}

// ---- convergence to the classical law ----

TEST(ContactConvergence, StifferContactsApproachTheClassicalLawAtTheirOwnE) {
  BP_EL_CENTRO_OR_SKIP(g);
  for (ContactLaw law : {ContactLaw::kKelvinVoigt, ContactLaw::kHertzdamp}) {
    const double k = stiffness_for(law);
    const double e_own = ct::single_collision(law, kMd, kMa, 0.6, k).e_effective;
    auto classical = contact_bridge(e_own);
    classical.analysis.dt_s = 0.0002;  // the reference: Wilson theta converged far below the differences
    const double ref = bp::run::analyze(classical, bp::model::ModelKind::kClassicalImpact, g, false).result.deck_peak_abs_x_m;
    auto diff = [&](double f) {
      auto b = contact_bridge();
      for (auto* s : {&b.left, &b.right}) *s->impact_stiffness_N_per_m *= f, *s->hertz_stiffness_N_per_m1_5 *= f;
      return std::abs(ct::analyze_contact(b, law, g, false).base.result.deck_peak_abs_x_m - ref) / ref;
    };
    const double d1 = diff(1.0), d30 = diff(30.0), d1000 = diff(1000.0);
    EXPECT_LT(d1000, d1) << ct::contact_law_name(law);
    EXPECT_LT(d1000, d30) << ct::contact_law_name(law);
    EXPECT_LT(d1000, 0.005) << ct::contact_law_name(law);
    BP_MEASURED("%s: |peak - classical(e = %.3f)| / classical = %.2e, %.2e, %.2e at 1, 30, 1000 x the stiffness",
                ct::contact_law_name(law), e_own, d1, d30, d1000);
  }
}

TEST(ContactModelBuild, MissingStiffnessAndZeroENameTheKey) {
  auto b = example_bridge();
  try {
    ct::build_contact_model(b, ContactLaw::kKelvinVoigt);
    FAIL();
  } catch (const bp::InputError& e) {
    EXPECT_EQ(e.info().key, "abutments.left.impact_stiffness");
  }
  try {
    ct::build_contact_model(b, ContactLaw::kJankowski);
    FAIL();
  } catch (const bp::InputError& e) {
    EXPECT_EQ(e.info().key, "abutments.left.hertz_stiffness");
  }
  auto z = contact_bridge(0.0);
  try {
    ct::build_contact_model(z, ContactLaw::kHertzdamp);
    FAIL();
  } catch (const bp::InputError& e) {
    EXPECT_EQ(e.info().key, "abutments.left.restitution");
    EXPECT_EQ(e.info().file, "example");
  }
  EXPECT_NO_THROW(ct::build_contact_model(z, ContactLaw::kKelvinVoigt));  // xi = 1 at e = 0
}

}  // namespace
