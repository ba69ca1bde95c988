// Model 2 (classical impact): a single collision against Newton's law, e = 1 conserving
// energy, a rigid wall, persistent contact (e = 0 and chatter), convergence under El Centro,
// and the impact sequence against an independent event-driven RK4 solver.

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <numbers>

#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
using bp::integrate::EventKind;
using bp::model::Model;

/// Two free masses (no springs, no ground motion) that meet after `gap`.
Model two_free_masses(double m1, double m2, double v1, double v2, double e, double gap) {
  Model m;
  m.kind = bp::model::ModelKind::kClassicalImpact;
  m.masses = {{"deck", m1}, {"abut_right", m2}};
  m.deck = 0;
  m.impacts = {{0, 1, gap, e, bp::model::Side::kRight}};
  m.initial_x_m = {0.0, 0.0};
  m.initial_v_m_s = {v1, v2};
  return m;
}

class SingleCollision : public ::testing::TestWithParam<double> {};

TEST_P(SingleCollision, VelocitiesAndDissipationEqualNewtonsLaw) {
  const double e = GetParam();
  const double m1 = 8.0e5, m2 = 2.0e5, v1 = 0.7, v2 = -0.3, gap = 0.025;
  const auto r = run(two_free_masses(m1, m2, v1, v2, e, gap), quiet(0.1, 0.01), 0.001);
  ASSERT_GE(r.events.size(), 1u);
  const auto& ev = r.events.front();
  ASSERT_EQ(ev.kind, EventKind::kImpact);
  const double w = v1 - v2;
  const double v1p = v1 - (1.0 + e) * m2 / (m1 + m2) * w;
  const double v2p = v2 + (1.0 + e) * m1 / (m1 + m2) * w;
  const double de = (1.0 - e * e) * m1 * m2 * w * w / (2.0 * (m1 + m2));
  auto rel = [](double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); };
  EXPECT_LT(std::abs(ev.t_s - gap / w), 1e-12);
  EXPECT_LT(rel(ev.closing_speed_m_s, w), 1e-12);
  EXPECT_LT(rel(ev.deck_v_after_m_s, v1p), 1e-12);
  EXPECT_LT(rel(ev.abut_v_after_m_s, v2p), 1e-12);
  if (e < 1.0) EXPECT_LT(rel(ev.dissipated_J, de), 1e-12);
  else EXPECT_EQ(ev.dissipated_J, 0.0);
  EXPECT_LT(rel(ev.deck_loss_J, 0.5 * m1 * (v1 * v1 - v1p * v1p)), 1e-12);
  EXPECT_EQ(r.impacts_right, 1);
  EXPECT_LT(rel(r.energy.impact_dissipated_J + r.energy.kinetic_J, 0.5 * m1 * v1 * v1 + 0.5 * m2 * v2 * v2),
            1e-12);
}

INSTANTIATE_TEST_SUITE_P(Restitution, SingleCollision, ::testing::Values(0.0, 0.4, 0.7, 1.0),
                         [](const auto& info) { return std::string("e").append(std::to_string(static_cast<int>(info.param * 10))); });

bp::model::BridgeSpec undamped_bridge(double e) {
  auto b = example_bridge();
  b.pier_damping_ratio = 0.0;
  b.left.restitution = b.right.restitution = e;
  return b;
}

/// Energy lost per step by Wilson's theta method on an undamped oscillator at dt/T, from
/// the spectral radius of its amplification matrix (independent of the library).
double wilson_energy_loss_per_step(double dt_over_t, double theta) {
  const double w = 2.0 * std::numbers::pi, h = dt_over_t, th = theta * h;
  Eigen::Matrix3d A;
  for (int col = 0; col < 3; ++col) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    s(col) = 1.0;
    const double a0 = 6.0 / (th * th), a2 = 6.0 / th;
    const double x_th = (a0 * s(0) + a2 * s(1) + 2.0 * s(2)) / (w * w + a0);
    const double a_th = a0 * (x_th - s(0)) - a2 * s(1) - 2.0 * s(2);
    const double a1 = s(2) + (a_th - s(2)) / theta;
    A.col(col) << s(0) + h * s(1) + h * h / 6.0 * (a1 + 2.0 * s(2)), s(1) + h / 2.0 * (a1 + s(2)), a1;
  }
  double rho = 0.0;
  Eigen::EigenSolver<Eigen::Matrix3d> eig(A);
  for (int i = 0; i < 3; ++i)
    if (std::abs(eig.eigenvalues()(i).imag()) > 0) rho = std::max(rho, std::abs(eig.eigenvalues()(i)));
  return 1.0 - rho * rho;
}

TEST(Model2Energy, FreeAbutmentLosesOnlyWilsonsAlgorithmicDamping) {
  // An abutment mass ringing on its soil spring, nothing else: the only energy that leaves
  // is the method's algorithmic damping, which the amplification matrix predicts.
  auto b = undamped_bridge(1.0);
  b.left.gap_m = b.right.gap_m = 1.0;
  b.right.initial_velocity_m_s = 0.5;
  const auto m = bp::model::build_model(b, bp::model::ModelKind::kClassicalImpact);
  const double T = 2.0 * std::numbers::pi * std::sqrt(*b.right.mass_kg / b.right.stiffness_N_per_m);
  for (double dt : {0.002, 0.001}) {
    const auto r = run(m, quiet(10.0, 0.01), dt);
    const double lost = r.energy.residual_J() / r.energy.initial_J;
    const double predicted = 1.0 - std::pow(1.0 - wilson_energy_loss_per_step(dt / T, 1.4), 10.0 / dt);
    // The energy measure oscillates by O((w dt)^2) about the mean decay: 10 %.
    EXPECT_NEAR(lost, predicted, 0.1 * predicted) << dt;
  }
}

TEST(Model2Energy, ElasticImpactsLoseNothingAndBalanceAtSecondOrder) {
  const auto m = bp::model::build_model(undamped_bridge(1.0), bp::model::ModelKind::kClassicalImpact);
  const auto g = sine(3.0, 1.5, 10.0, 0.005);
  std::vector<double> dts, errs;
  for (double dt : {0.001, 0.0005, 0.00025}) {
    const auto r = run(m, g, dt);
    EXPECT_GT(r.impacts_left + r.impacts_right, 50);
    EXPECT_EQ(r.energy.impact_dissipated_J, 0.0);
    dts.push_back(dt);
    errs.push_back(r.balance_error_rel);
  }
  // What remains is Wilson's algorithmic damping of the abutment modes (T = 0.23 s, see
  // the test above): about 3e-4 of the input at dt = 0.001 for this 10 s sine, 4e-5 at
  // 0.0005, falling faster than second order.
  BP_MEASURED("e = 1, sine 3 m/s2 1.5 Hz 10 s: balance_error_rel %.3e (dt 0.001), %.3e (0.0005), %.3e (0.00025), "
              "slope %.2f", errs[0], errs[1], errs[2], loglog_slope(dts, errs));
  EXPECT_LT(errs[0], 5e-4);
  EXPECT_LT(errs[1], 1e-4);
  EXPECT_GE(loglog_slope(dts, errs), 1.8);
}

TEST(Model2Energy, LedgerBalancesWithDissipativeImpacts) {
  const auto m = bp::model::build_model(example_bridge(), bp::model::ModelKind::kClassicalImpact);
  const auto r = run(m, record_10s(), 0.001);
  EXPECT_GT(r.energy.impact_dissipated_J, 0.0);
  EXPECT_LT(r.balance_error_rel, 1e-4);
  // What the deck loses the impacts dissipate or hand to the abutments: event by event,
  // the deck's loss less the abutment's kinetic gain is the (1 - e^2) law's dissipation.
  // (To the rounding of the kinetic energies whose differences these are.)
  const double ma = *example_bridge().right.mass_kg, md = example_bridge().deck_mass_kg;
  double handed = 0.0;
  for (const auto& e : r.events) {
    const double va0 = e.abut_v_before_m_s, va1 = e.abut_v_after_m_s, vd0 = e.deck_v_before_m_s;
    const double gain = 0.5 * ma * (va1 * va1 - va0 * va0);
    const double scale = ma * (va0 * va0 + va1 * va1) + md * (vd0 * vd0 + e.deck_v_after_m_s * e.deck_v_after_m_s);
    EXPECT_NEAR(e.deck_loss_J - gain, e.dissipated_J, 1e-14 * scale);
    handed += gain;
  }
  // The abutments' share is not negligible here (so the sum below tests what it says); its
  // sign is the record's: El Centro's impacts hand the abutments energy, the synthetic
  // record's take more back.
  EXPECT_GT(std::abs(handed), 1e-3 * r.energy.impact_dissipated_J);
  EXPECT_NEAR(r.energy.deck_impact_loss_J, r.energy.impact_dissipated_J + handed, 1e-9 * r.energy.deck_impact_loss_J);
}

TEST(Model2RigidWall, HeavyStiffAbutmentActsAsAWall) {
  // Abutment mass and stiffness 1e4 times the deck's: the deck rebounds with -e v.
  auto b = example_bridge();
  b.pier_damping_ratio = 0.0;
  const double md = b.deck_mass_kg, kp = b.pier_stiffness_N_per_m;
  b.right.mass_kg = 1e4 * md;
  b.right.stiffness_N_per_m = b.right.tension_stiffness_N_per_m = 1e4 * kp;
  b.left.gap_m = 10.0;  // never reached
  const double v0 = 0.5, gap = b.right.gap_m, e = 0.6;
  b.right.restitution = e;
  b.initial_deck_velocity_m_s = v0;
  const auto m = bp::model::build_model(b, bp::model::ModelKind::kClassicalImpact);
  const auto r = run(m, quiet(0.2, 0.01), 1e-4);
  ASSERT_GE(r.events.size(), 1u);
  const auto& ev = r.events.front();
  const double w = std::sqrt(kp / md);
  const double v_in = std::sqrt(v0 * v0 - w * w * gap * gap);  // deck on its pier reaches the gap
  EXPECT_NEAR(ev.t_s, std::asin(gap * w / v0) / w, 1e-9);
  EXPECT_NEAR(ev.deck_v_before_m_s, v_in, 1e-7 * v_in);  // Wilson's own error here is ~1e-8
  EXPECT_NEAR(ev.deck_v_after_m_s, -e * v_in, 2e-4 * v_in);  // the wall moves by (1+e) md/(md+ma)
  EXPECT_NEAR(ev.abut_v_after_m_s, 0.0, 2e-4 * v_in);
}

/// Separation of each pair at every output step.
double min_separation(const Model& m, const bp::integrate::RunResult& r) {
  double dmin = 1e300;
  const int n = m.dof();
  for (std::size_t i = 0; i < r.history.t_s.size(); ++i)
    for (const auto& p : m.impacts)
      dmin = std::min(dmin, p.gap_m - (r.history.x_m[i * n + p.a] - r.history.x_m[i * n + p.b]));
  return dmin;
}

int count(const bp::integrate::RunResult& r, EventKind k) {
  int c = 0;
  for (const auto& e : r.events) c += e.kind == k;
  return c;
}

TEST(Model2PersistentContact, PlasticImpactsStickAndPart) {
  const auto m = bp::model::build_model(undamped_bridge(0.0), bp::model::ModelKind::kClassicalImpact);
  const auto r = run(m, record_10s(), 0.001, true);
  EXPECT_GT(r.impacts_left + r.impacts_right, 0);
  EXPECT_GT(count(r, EventKind::kContactBegin), 0);
  EXPECT_GT(count(r, EventKind::kContactEnd), 0);
  EXPECT_GE(min_separation(m, r), -1e-9);
  EXPECT_LT(r.balance_error_rel, 1e-3);
}

TEST(Model2PersistentContact, ChatterUnderASlowPulseEndsInContact) {
  // e = 0.3, the deck pushed into the left abutment by a slow half-sine pulse and then
  // released: rebounds die away geometrically, the bodies move as one, then part.
  auto b = undamped_bridge(0.3);
  b.pier_damping_ratio = 0.05;
  b.left.gap_m = b.right.gap_m = 0.002;
  const auto m = bp::model::build_model(b, bp::model::ModelKind::kClassicalImpact);
  const auto g = sine(3.0, 0.25, 4.0, 0.01);  // a_g > 0 for 2 s: the load -m a_g pushes left
  for (double dt : {0.005, 0.001}) {
    const auto r = run(m, g, dt, true);
    EXPECT_GT(r.impacts_left, 2) << dt;
    EXPECT_GE(count(r, EventKind::kContactBegin), 1) << dt;
    EXPECT_GE(count(r, EventKind::kContactEnd), 1) << dt;
    EXPECT_LT(r.impacts_left + r.impacts_right, 2000) << dt;
    EXPECT_GE(min_separation(m, r), -1e-9) << dt;
    EXPECT_NEAR(r.history.t_s.back(), 4.0, 1e-12);
  }
}

// ---- an independent event-driven reference: RK4 with bisection on the separation -------

struct Rk4Impact {
  double t, w;
};

/// Model 2 of `b` under `g`, by classical RK4 at step h with impacts located by bisection
/// and Newton's law applied there; stops after `n` impacts. Written without the library's
/// engine, from physics.md's equations.
std::vector<Rk4Impact> rk4_impacts(const bp::model::BridgeSpec& b, const bp::motion::GroundMotion& g,
                                   double h, std::size_t n) {
  const bp::motion::Excitation ag(g);
  const double mL = *b.left.mass_kg, md = b.deck_mass_kg, mR = *b.right.mass_kg;
  const double kp = b.pier_stiffness_N_per_m, cp = b.pier_damping();
  using S = std::array<double, 6>;  // xL, xd, xR, vL, vd, vR
  auto soilR = [&](double u) { return u > 0 ? b.right.stiffness_N_per_m * u : b.right.tension_stiffness_N_per_m * u; };
  auto soilL = [&](double u) { return u < 0 ? b.left.stiffness_N_per_m * u : b.left.tension_stiffness_N_per_m * u; };
  auto f = [&](double t, const S& s) {
    const double a = ag(t);
    return S{s[3], s[4], s[5], (-soilL(s[0]) - b.left.damping_N_s_per_m * s[3]) / mL - a,
             (-kp * s[1] - cp * s[4]) / md - a, (-soilR(s[2]) - b.right.damping_N_s_per_m * s[5]) / mR - a};
  };
  auto step = [&](double t, const S& s, double dt) {
    auto add = [](const S& x, const S& k, double c) {
      S y;
      for (int i = 0; i < 6; ++i) y[i] = x[i] + c * k[i];
      return y;
    };
    const S k1 = f(t, s), k2 = f(t + dt / 2, add(s, k1, dt / 2)), k3 = f(t + dt / 2, add(s, k2, dt / 2)),
            k4 = f(t + dt, add(s, k3, dt));
    S y;
    for (int i = 0; i < 6; ++i) y[i] = s[i] + dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    return y;
  };
  auto dR = [&](const S& s) { return b.right.gap_m - (s[1] - s[2]); };
  auto dL = [&](const S& s) { return b.left.gap_m - (s[0] - s[1]); };
  std::vector<Rk4Impact> out;
  S s{};
  double t = 0.0;
  const double T = g.duration_s();
  while (t < T && out.size() < n) {
    const double dt = std::min(h, T - t);
    S y = step(t, s, dt);
    if (dR(y) < 0 || dL(y) < 0) {
      const bool right = dR(y) < 0;
      double lo = 0, hi = dt;
      for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (lo + hi);
        const S ym = step(t, s, mid);
        ((right ? dR(ym) : dL(ym)) < 0 ? hi : lo) = mid;
      }
      y = step(t, s, hi);
      t += hi;
      const double e = right ? *b.right.restitution : *b.left.restitution;
      const int ia = right ? 1 : 0, ib = right ? 2 : 1;
      const double ma = right ? md : mL, mb = right ? mR : md;
      const double w = y[3 + ia] - y[3 + ib];
      y[3 + ia] -= (1 + e) * mb / (ma + mb) * w;
      y[3 + ib] += (1 + e) * ma / (ma + mb) * w;
      out.push_back({t, w});
    } else {
      t += dt;
    }
    s = y;
  }
  return out;
}

TEST(Model2ElCentro, ImpactSequenceMatchesAnIndependentEventDrivenSolver) {
  const auto b = example_bridge();
  BP_EL_CENTRO_OR_SKIP(g);
  const auto ref = rk4_impacts(b, g, 2e-5, 8);
  ASSERT_EQ(ref.size(), 8u);
  const auto m = bp::model::build_model(b, bp::model::ModelKind::kClassicalImpact);
  const auto r = run(m, g, 0.0005);
  std::vector<bp::integrate::Event> impacts;
  for (const auto& e : r.events)
    if (e.kind == EventKind::kImpact) impacts.push_back(e);
  ASSERT_GE(impacts.size(), ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    BP_MEASURED("impact %zu: t %.6f s (RK4 %.6f), closing speed %.6f m/s (RK4 %.6f)", i, impacts[i].t_s, ref[i].t,
                impacts[i].closing_speed_m_s, ref[i].w);
    EXPECT_NEAR(impacts[i].t_s, ref[i].t, 1e-4) << "impact " << i;
    EXPECT_NEAR(impacts[i].closing_speed_m_s, ref[i].w, 2e-3 * std::abs(ref[i].w)) << "impact " << i;
  }
}

TEST(Model2ElCentro, PeakConvergesAndFirstImpactTimesAgree) {
  const auto m = bp::model::build_model(example_bridge(), bp::model::ModelKind::kClassicalImpact);
  BP_EL_CENTRO_OR_SKIP(g);
  const auto ref = run(m, g, 0.005 / 64);
  std::vector<double> dts, errs;
  for (int k = 0; k <= 4; ++k) {
    const double dt = 0.005 / std::pow(2.0, k);
    dts.push_back(dt);
    errs.push_back(std::abs(run(m, g, dt).deck_peak_abs_x_m - ref.deck_peak_abs_x_m));
  }
  BP_MEASURED("model 2 El Centro: slope of peak error %.2f", loglog_slope(dts, errs));
  EXPECT_GE(loglog_slope(dts, errs), 1.8);
  auto impact_times = [&](double dt) {
    std::vector<double> t;
    for (const auto& e : run(m, g, dt).events)
      if (e.kind == EventKind::kImpact && t.size() < 5) t.push_back(e.t_s);
    return t;
  };
  const auto a = impact_times(0.001), c = impact_times(0.0005);
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(c.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    BP_MEASURED("impact %d: t %.7f s (dt 0.001), %.7f s (dt 0.0005)", i, a[i], c[i]);
    EXPECT_NEAR(a[i], c[i], 1e-4) << "impact " << i;
  }
}

TEST(Model2Events, AFreeDecksImpactIsLocatedToRounding) {
  // Without a pier the deck coasts at v0 (every integrator is exact for it) and hits the
  // right abutment at g / v0. Location stops at the rounding of the separation (4 eps of
  // the positions, over |d'| = v0, about 1.5e-16 s here), not at a bracket 4e-16 h wide
  // that rounding cannot resolve.
  auto b = example_bridge();
  b.pier_stiffness_N_per_m = 0.0;
  b.pier_damping_ratio.reset();
  b.pier_damping_N_s_per_m.reset();
  const double v0 = 0.3;
  b.initial_deck_velocity_m_s = v0;
  const auto m = bp::model::build_model(b, bp::model::ModelKind::kClassicalImpact);
  const double t_star = b.right.gap_m / v0;
  for (double dt : {0.01, 0.0037, 0.001}) {
    const auto r = run(m, quiet(0.2, 0.01), dt);
    ASSERT_FALSE(r.events.empty());
    const auto& e = r.events.front();
    EXPECT_EQ(e.kind, EventKind::kImpact);
    BP_MEASURED("free deck at dt %g: impact at %.17g s, g / v0 = %.17g s", dt, e.t_s, t_star);
    EXPECT_NEAR(e.t_s, t_star, 1e-15) << dt;
    EXPECT_NEAR(e.closing_speed_m_s, v0, 1e-13 * v0) << dt;  // (the sub-step's own rounding)
  }
}

TEST(Model2Events, WithoutLocationImpactsConvergeOnlyAtFirstOrder) {
  // The proof that locating each impact inside the step matters.
  const auto b = example_bridge();
  BP_EL_CENTRO_OR_SKIP(g);
  const auto ref = rk4_impacts(b, g, 2e-5, 1);
  const auto m = bp::model::build_model(b, bp::model::ModelKind::kClassicalImpact);
  std::vector<double> dts, located, unlocated;
  for (int k = 0; k <= 3; ++k) {
    const double dt = 0.002 / std::pow(2.0, k);
    dts.push_back(dt);
    located.push_back(std::abs(run(m, g, dt, false, true).events.front().closing_speed_m_s - ref[0].w));
    unlocated.push_back(std::abs(run(m, g, dt, false, false).events.front().closing_speed_m_s - ref[0].w));
  }
  BP_MEASURED("first impact's closing speed: slope %.2f located, %.2f unlocated", loglog_slope(dts, located),
              loglog_slope(dts, unlocated));
  EXPECT_LT(loglog_slope(dts, unlocated), 1.4);
  EXPECT_GE(loglog_slope(dts, located), 1.8);
}

}  // namespace

TEST(Model2Energy, TheLedgerIsTheSumOfItsEventsToRounding) {
  // Every joule the impacts take is booked by an event: the ledger's deck loss L2 is the sum
  // of the events' deck losses and its impact dissipation the sum of theirs (impacts and
  // plastic collapses, persistent contact included), to the rounding of the sums.
  auto chatter = example_bridge();
  chatter.left.restitution = chatter.right.restitution = 0.0;  // every impact a plastic collapse
  auto low = example_bridge();
  low.left.restitution = low.right.restitution = 0.3;
  for (const auto& [name, b] : {std::pair<const char*, bp::model::BridgeSpec>{"e = 0.6", example_bridge()},
                                {"e = 0 (collapses)", chatter}, {"e = 0.3", low}})
    for (auto integrator : {bp::model::IntegratorKind::kWilsonTheta, bp::model::IntegratorKind::kExact}) {
      SCOPED_TRACE(std::string(name) + ", " + bp::model::integrator_name(integrator));
      bp::integrate::SolverSettings s;
      s.integrator = integrator;
      s.dt_s = 0.005;
      s.record_history = false;
      const auto r = bp::integrate::simulate(bp::model::build_model(b, bp::model::ModelKind::kClassicalImpact),
                                             record_10s(), s);
      double loss = 0.0, dissipated = 0.0, magnitude = 0.0;
      int collapses = 0;
      for (const auto& e : r.events) {
        loss += e.deck_loss_J, dissipated += e.dissipated_J, magnitude += std::abs(e.deck_loss_J);
        collapses += e.kind == bp::integrate::EventKind::kContactBegin;
      }
      ASSERT_GT(r.events.size(), 20u);
      const double eps = 1e-13 * (magnitude + std::abs(r.energy.impact_dissipated_J));
      EXPECT_NEAR(r.energy.deck_impact_loss_J, loss, eps);
      EXPECT_NEAR(r.energy.impact_dissipated_J, dissipated, eps);
      if (std::string(name).find("collapses") != std::string::npos) {
        EXPECT_GT(collapses, 5);
      }
    }
}

TEST(Model2Chatter, ReboundsAreResolvedUntilTheirChatterLastsATenthOfAMicrosecond) {
  // A bouncing ball: a constant ground acceleration presses the deck into a heavy, stiff
  // right abutment (at rest at its own static offset), e = 0.5. Each rebound's flight is
  // t_next = 2 ws / |dd| (ws the separating speed, dd the separation's acceleration), the
  // remaining chatter t_next / (1 - e); the engine resolves each rebound as an impact and
  // collapses the sequence into persistent contact at the first whose chatter is under
  // kChatterTime = 1e-7 s. So the flight before that last impact, t_next / e, had a chatter
  // of 1e-7 to 2e-7 s: any other threshold shows here.
  auto b = example_bridge();
  b.pier_damping_ratio = 0.0;
  const double md = b.deck_mass_kg, A = 1.0, e = 0.5;
  b.right.mass_kg = 1e4 * md;
  b.right.stiffness_N_per_m = b.right.tension_stiffness_N_per_m = 1e16;
  b.right.restitution = e;
  b.right.gap_m = 0.001;
  b.right.initial_displacement_m = *b.right.mass_kg * A / b.right.stiffness_N_per_m;
  b.left.gap_m = 10.0;  // never reached
  bp::motion::GroundMotion g;
  g.source = "constant -1 m/s2";
  g.dt_s = 0.01;
  g.accel_m_s2.assign(51, -A);  // the force m A toward the right abutment
  bp::integrate::SolverSettings s;
  s.integrator = bp::model::IntegratorKind::kExact;
  s.dt_s = 0.01;
  s.record_history = false;
  const auto r = bp::integrate::simulate(bp::model::build_model(b, bp::model::ModelKind::kClassicalImpact), g, s);
  std::size_t begin = 0;
  while (begin < r.events.size() && r.events[begin].kind != EventKind::kContactBegin) ++begin;
  ASSERT_LT(begin, r.events.size()) << "the chatter must end in persistent contact";
  ASSERT_GE(begin, 10u) << "rebounds resolved one by one first";
  for (std::size_t i = 0; i < begin; ++i) ASSERT_EQ(r.events[i].kind, EventKind::kImpact) << i;
  const double flight = r.events[begin - 1].t_s - r.events[begin - 2].t_s;
  BP_MEASURED("bouncing deck, e 0.5: %zu impacts, the chatter before the last %.3g s", begin, flight / (1.0 - e));
  EXPECT_GT(flight / (1.0 - e), 0.9e-7);
  EXPECT_LT(flight / (1.0 - e), 2.2e-7);
}
