// A yielding pier in the bridge file ([pier] law = "elastoplastic" or "bilinear", yield_force
// or yield_displacement, post_yield_ratio): bilinear with kinematic hardening is a spring b k_p beside an
// elastic-perfectly-plastic spring (1 - b) k_p yielding at (1 - b) F_y. Checked against a
// closed form (a step force), the textbook elastoplastic SDOF under El Centro, the other
// integrators, model 2 against model 1, and its refusals.

#include <cmath>
#include <numbers>
#include <string>

#include "bridgepound/contact/analysis.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/run/response.hpp"
#include "bridgepound/run/run.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
using bp::integrate::EventKind;
using bp::model::ModelKind;

/// A deck of 1 kg on its pier, the abutments 10 m away (never reached).
bp::model::BridgeSpec sdof(double k, double zeta) {
  bp::model::BridgeSpec b;
  b.file = "sdof";
  b.deck_mass_kg = 1.0;
  b.pier_stiffness_N_per_m = k;
  b.pier_damping_ratio = zeta;
  bp::model::AbutmentSpec a;
  a.gap_m = 10.0;
  a.mass_kg = 1.0;
  a.restitution = 1.0;
  b.left = b.right = a;
  return b;
}

TEST(YieldingPier, BilinearUnderAStepForceMatchesItsClosedForm) {
  // m = 1, k = 100 (w = 10), F_y = 1 (u_y = 0.01), b = 0.1, F0 = 1.5 from t = 0. Elastic:
  // x = F0/k (1 - cos w t) to u_y; yielding: m x'' + b k x + (1 - b) F_y = F0, about
  // x* = (F0 - (1 - b) F_y) / (b k) at w sqrt(b), to its peak, where it unloads; then elastic
  // about (F0 + (1 - b) k x_p) / k with x_p = x_max - u_y, its swing 2 (x_max - x_e) < 2 u_y.
  const double k = 100.0, w = 10.0, fy = 1.0, hr = 0.1, f0 = 1.5, uy = fy / k;
  auto b = sdof(k, 0.0);
  b.pier_damping_ratio.reset();
  b.pier_law = bp::model::PierLaw::kBilinear;
  b.pier_yield_force_N = fy;
  b.pier_post_yield_ratio = hr;
  const double t_y = std::acos(1.0 - uy * k / f0) / w, v_y = f0 / k * w * std::sin(w * t_y);
  const double xs = (f0 - (1.0 - hr) * fy) / (hr * k), wb = w * std::sqrt(hr);
  const double A = uy - xs, B = v_y / wb, x_max = xs + std::hypot(A, B);
  const double t_u = t_y + std::atan2(B, A) / wb;
  const double xp = x_max - uy, x_e = (f0 + (1.0 - hr) * k * xp) / k;
  ASSERT_LT(x_max - x_e, uy);  // (stays elastic after the unloading)
  const auto g = constant_record(-f0, 3.0, 0.01);
  const auto a = bp::run::analyze(b, ModelKind::kGapSpring, g, false);
  const auto& r = a.result;
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].kind, EventKind::kYield);
  EXPECT_NEAR(r.events[0].t_s, t_y, 1e-9);
  EXPECT_EQ(r.events[1].kind, EventKind::kUnload);
  EXPECT_NEAR(r.events[1].t_s, t_u, 1e-9);
  EXPECT_NEAR(r.deck_max_x_m, x_max, 1e-10);
  EXPECT_NEAR(r.deck_min_x_m, 0.0, 1e-15);
  EXPECT_NEAR(r.energy.plastic_J, (1.0 - hr) * fy * xp, 1e-10);
  EXPECT_LT(r.balance_error_rel, 1e-10);
  const auto p = bp::run::response(a);
  ASSERT_TRUE(p.pier_yield.has_value());
  EXPECT_TRUE(p.pier_yield->yielded);
  EXPECT_NEAR(p.pier_yield->ductility, x_max / uy, 1e-8);
  EXPECT_NEAR(p.pier_yield->residual_displacement_m, (1.0 - hr) * xp, 1e-10);
  EXPECT_NEAR(p.pier_spring_N, fy + hr * k * (x_max - uy), 1e-8);  // on the backbone at the peak
  BP_MEASURED("bilinear pier, step force: yield %.12f s (closed form %.12f), unload %.12f s (%.12f), peak %.12g m "
              "(%.12g)", r.events[0].t_s, t_y, r.events[1].t_s, t_u, r.deck_max_x_m, x_max);
}

TEST(YieldingPier, ElastoplasticSdofUnderElCentroAsInTheTextbook) {
  // T = 0.5 s, zeta = 5 %, the 1559-point El Centro record; normalised strengths
  // f_y / f_o = 1, 0.5, 0.25, 0.125, f_o the elastic system's peak force. The textbook's
  // (Chopra, Dynamics of Structures, §7.4, as recalled; bridges-literature.md §3) u_o =
  // 2.25 in, f_o = 0.919 w; u_m = 1.62, 1.75, 2.07 in and ductility 1.44, 3.11, 7.36 for
  // 0.5, 0.25, 0.125, from a step-by-step solution: asserted to a unit of their last
  // printed digit (u_o and f_o to half of it). An independent solution (tools/reference/
  // epp_sdof.py: Newmark's average acceleration with a return map at dt / 20, the record
  // interpolated linearly) to 2e-4, its own error (docs/validation.md).
  const std::string path = shared_motion("elcentro-1940-ns-1559pts-dt002.at2");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent: skipped";
  bp::motion::MotionRequest req;
  req.source = path;
  const auto g = bp::motion::read_motion(req);
  const double in = 0.0254, w = 2.0 * std::numbers::pi / 0.5, k = w * w, weight = 9.80665;
  auto b = sdof(k, 0.05);
  b.pier_law = bp::model::PierLaw::kElastoplastic;
  auto linear = b;
  linear.pier_law = bp::model::PierLaw::kElastic;
  const auto elastic = bp::run::analyze(linear, ModelKind::kGapSpring, g, false);
  const double uo = elastic.result.deck_peak_abs_x_m, fo = k * uo;
  BP_MEASURED("El Centro 1559 points, T 0.5 s, 5 %%: u_o = %.4f in, f_o = %.4f w", uo / in, fo / weight);
  EXPECT_NEAR(uo / in, 2.25, 0.005);
  EXPECT_NEAR(fo / weight, 0.919, 0.0005);
  const double fbar[] = {0.5, 0.25, 0.125}, um_in[] = {1.62, 1.75, 2.07}, mu[] = {1.44, 3.11, 7.36};
  const double um_ref_in[] = {1.624413, 1.745357, 2.064597}, mu_ref[] = {1.446105, 3.107547, 7.351885};
  for (int i = 0; i < 3; ++i) {
    b.pier_yield_force_N = fbar[i] * fo;
    const auto a = bp::run::analyze(b, ModelKind::kGapSpring, g, false);
    const auto p = bp::run::response(a);
    ASSERT_TRUE(p.pier_yield.has_value());
    const double um = a.result.deck_peak_abs_x_m;
    BP_MEASURED("  f_y/f_o = %g: u_m = %.4f in, ductility %.4f, residual %.4f in, plastic work %.4g J", fbar[i],
                um / in, p.pier_yield->ductility, p.pier_yield->residual_displacement_m / in, a.result.energy.plastic_J);
    EXPECT_NEAR(um / in, um_in[i], 0.01);
    EXPECT_NEAR(p.pier_yield->ductility, mu[i], 0.01);
    EXPECT_NEAR(um / in, um_ref_in[i], 2e-4 * um_ref_in[i]);
    EXPECT_NEAR(p.pier_yield->ductility, mu_ref[i], 2e-4 * mu_ref[i]);
    EXPECT_GT(a.result.energy.plastic_J, 0.0);
    EXPECT_LT(a.result.balance_error_rel, 1e-8);
    // The other integrators converge on it: Newmark and Wilson at dt / 20 to 1e-4.
    for (auto integ : {bp::model::IntegratorKind::kNewmark, bp::model::IntegratorKind::kWilsonTheta}) {
      auto bn = b;
      bn.analysis.integrator = integ;
      bn.analysis.dt_s = g.dt_s / 20.0;
      const auto n = bp::run::analyze(bn, ModelKind::kGapSpring, g, false);
      EXPECT_NEAR(n.result.deck_peak_abs_x_m, um, 1e-4 * um) << bp::model::integrator_name(integ);
    }
  }
}

TEST(YieldingPier, ModelTwoWithoutImpactsIsModelOne) {
  // The abutment masses never reached: model 2's deck (dof 1) is model 1's (dof 0).
  auto b = example_bridge();
  b.left.gap_m = b.right.gap_m = 1.0;
  b.pier_law = bp::model::PierLaw::kBilinear;
  b.pier_yield_force_N = 0.3 * b.pier_stiffness_N_per_m * 0.02;
  b.pier_post_yield_ratio = 0.02;
  const auto g = synthetic_10s();
  const auto m1 = bp::run::analyze(b, ModelKind::kGapSpring, g, false);
  const auto m2 = bp::run::analyze(b, ModelKind::kClassicalImpact, g, false);
  ASSERT_EQ(m2.model.plastic_springs.size(), 1u);
  EXPECT_EQ(m2.model.plastic_springs[0].dof, 1);
  EXPECT_GT(m1.result.energy.plastic_J, 0.0);
  EXPECT_NEAR(m2.result.deck_peak_abs_x_m, m1.result.deck_peak_abs_x_m, 1e-12);
  EXPECT_NEAR(m2.result.energy.plastic_J, m1.result.energy.plastic_J, 1e-9 * m1.result.energy.plastic_J);
  EXPECT_GT(m1.result.kernel_steps, m1.result.steps / 2);  // the kernels take its states
}

std::string error_of(const std::string& pier_lines) {
  const std::string text = "[deck]\nmass = 1e6\n[pier]\nstiffness = 5e7\n" + pier_lines +
                           "[abutments]\ngap = 0.025\nstiffness = 1.5e8\n";
  try {
    bp::io::parse_bridge(text, "b.toml");
  } catch (const bp::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YieldingPier, ItsKeysAreCheckedAndAnIdleOneIsAnError) {
  auto has = [](const std::string& pier, const std::string& what) {
    const std::string m = error_of(pier);
    EXPECT_NE(m.find(what), std::string::npos) << pier << " gave: " << m;
  };
  has("yield_force = 1e6\n", "b.toml:5: key 'pier.yield_force'");            // the elastic law: idle
  has("law = \"elastic\"\nyield_force = 1e6\n", "has no effect");
  has("law = \"plastic\"\n", "pier.law");
  has("law = \"elastoplastic\"\n", "missing: the yield force");
  has("law = \"elastoplastic\"\nyield_force = 1e6\npost_yield_ratio = 0.02\n", "pier.post_yield_ratio");
  has("law = \"bilinear\"\nyield_force = 1e6\n", "missing: the bilinear pier's post-yield");
  has("law = \"bilinear\"\nyield_force = 1e6\npost_yield_ratio = 1.0\n", "0 <= b < 1");
  has("law = \"elastoplastic\"\nyield_force = 1e6\nyield_displacement = 0.02\n", "not both");
  has("law = \"elastoplastic\"\nyield_force = -1\n", "expected a yield force > 0");
  has("law = \"elastoplastic\"\nyield_force = \"3 m\"\n", "pier.yield_force");
  EXPECT_EQ(error_of("law = \"bilinear\"\nyield_force = \"200 kip\"\npost_yield_ratio = 0.02\n"), "");
  const auto b = bp::io::parse_bridge("[deck]\nmass = 1e6\n[pier]\nstiffness = 5e7\nlaw = \"elastoplastic\"\n"
                                      "yield_displacement = \"1 in\"\n[abutments]\ngap = 0.025\nstiffness = 1.5e8\n",
                                      "b.toml");
  EXPECT_DOUBLE_EQ(*b.pier_yield_force_N, 5e7 * 0.0254);
}

TEST(YieldingPier, TheContactLawsRefuseIt) {
  auto b = bp::io::parse_bridge("[deck]\nmass = 8e5\n[pier]\nstiffness = 4.93e7\nlaw = \"elastoplastic\"\nyield_force = 1e6\n"
                                "[abutments]\ngap = 0.025\nstiffness = 1.5e8\nmass = 2e5\nrestitution = 0.6\n"
                                "impact_stiffness = 2.5e9\n",
                                "b.toml");
  try {
    bp::contact::analyze_contact(b, bp::contact::ContactLaw::kLinear, synthetic_10s(), false, {});
    FAIL() << "a yielding pier ran with a contact law";
  } catch (const bp::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("b.toml:6"), std::string::npos) << m;
    EXPECT_NE(m.find("pier.yield_force"), std::string::npos) << m;
  }
}

}  // namespace
