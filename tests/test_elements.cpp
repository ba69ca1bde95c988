// The engine's newer elements against closed forms (docs/adding-an-element.md): a spring
// and dashpot between two masses, a tension-only cable with slack, an elastic-perfectly-
// plastic spring to the ground with yield and unloading as events.

#include <cmath>
#include <string>
#include <vector>

#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
using bp::integrate::EventKind;
using bp::model::IntegratorKind;

bp::integrate::RunResult run(const bp::model::Model& m, const bp::motion::GroundMotion& g, double dt,
                             IntegratorKind integrator = IntegratorKind::kExact, bool history = true) {
  bp::integrate::SolverSettings s;
  s.integrator = integrator;
  s.dt_s = dt;
  s.record_history = history;
  return bp::integrate::simulate(m, g, s);
}

bp::model::Model two_masses(double m1, double m2, double k, double c, double x1, double x2) {
  bp::model::Model m;
  m.masses = {{"deck", m1}, {"frame", m2}};
  m.deck = 0;
  m.springs = {{0, 1, k, c}};
  m.initial_x_m = {x1, x2};
  m.initial_v_m_s = {0.0, 0.0};
  return m;
}

TEST(SpringDashpot, TwoFreeMassesVibrateAboutTheirCentreOfMass) {
  // m1, m2 joined by k and c, nothing to the ground: the centre of mass stays, and the
  // stretch u = x1 - x2 is a damped oscillator of mass m1 m2 / (m1 + m2).
  const double m1 = 8e5, m2 = 2e5, k = 5e7, x1 = 0.02, x2 = -0.01;
  for (const double zeta : {0.0, 0.05}) {
    const double mu = m1 * m2 / (m1 + m2), w = std::sqrt(k / mu), c = 2.0 * zeta * std::sqrt(k * mu);
    const double wd = w * std::sqrt(1.0 - zeta * zeta), u0 = x1 - x2, xc = (m1 * x1 + m2 * x2) / (m1 + m2);
    const auto r = run(two_masses(m1, m2, k, c, x1, x2), quiet(2.0, 0.01), 0.01);
    double worst = 0.0, worst_c = 0.0;
    for (std::size_t i = 0; i < r.history.t_s.size(); ++i) {
      const double t = r.history.t_s[i], a = r.history.x_m[2 * i], b = r.history.x_m[2 * i + 1];
      const double u = std::exp(-zeta * w * t) * (u0 * std::cos(wd * t) + zeta * w * u0 / wd * std::sin(wd * t));
      worst = std::max(worst, std::abs((a - b) - u));
      worst_c = std::max(worst_c, std::abs((m1 * a + m2 * b) / (m1 + m2) - xc));
    }
    BP_MEASURED("two masses, zeta %.2f: stretch within %.1e m of the closed form, centre within %.1e m", zeta, worst,
                worst_c);
    EXPECT_LT(worst, 1e-12 * u0) << zeta;
    EXPECT_LT(worst_c, 1e-15) << zeta;
    // What the dashpot takes is what the two masses lose.
    const double e0 = 0.5 * k * u0 * u0;
    EXPECT_NEAR(r.energy.damping_J, e0 - (r.energy.kinetic_J + r.energy.strain_J), 1e-10 * e0) << zeta;
    EXPECT_LT(r.balance_error_rel, 1e-10) << zeta;
    if (zeta == 0.0) {
      EXPECT_EQ(r.energy.damping_J, 0.0);
    }
  }
}

TEST(SpringDashpot, EveryIntegratorAndTheKernelAgreeWithTheGeneralPath) {
  // The coupled state runs on the general recurrence kernel (dense A, dense dashpots).
  const auto m = two_masses(8e5, 2e5, 5e7, 2e5, 0.02, -0.01);
  for (auto integrator : {IntegratorKind::kWilsonTheta, IntegratorKind::kNewmark, IntegratorKind::kHht,
                          IntegratorKind::kExact}) {
    bp::integrate::SolverSettings s;
    s.integrator = integrator;
    s.dt_s = 0.005;
    const auto fast = bp::integrate::simulate(m, quiet(3.0, 0.005), s);
    s.recurrence_kernel = false;
    const auto slow = bp::integrate::simulate(m, quiet(3.0, 0.005), s);
    SCOPED_TRACE(bp::model::integrator_name(integrator));
    EXPECT_GT(fast.kernel_steps, fast.steps / 2);
    EXPECT_NEAR(fast.energy.damping_J, slow.energy.damping_J, 1e-9 * slow.energy.damping_J);
    EXPECT_NEAR(fast.deck_peak_abs_x_m, slow.deck_peak_abs_x_m, 1e-12);
    EXPECT_NEAR(fast.balance_error_rel, slow.balance_error_rel, 1e-9);
    ASSERT_EQ(fast.history.x_m.size(), slow.history.x_m.size());
    for (std::size_t i = 0; i < fast.history.x_m.size(); ++i) ASSERT_NEAR(fast.history.x_m[i], slow.history.x_m[i], 1e-12);
  }
}

/// A mass on a spring to the ground with a cable from the ground: taut beyond the slack.
bp::model::Model mass_with_cable(double m, double kp, double kc, double slack, double v0) {
  bp::model::Model model;
  model.masses = {{"deck", m}};
  model.deck = 0;
  model.ground_springs = {{0, kp, kp}};
  model.cables = {{bp::model::kGround, 0, slack, kc, 0.0, bp::model::Side::kRight}};
  model.initial_x_m = {0.0};
  model.initial_v_m_s = {v0};
  return model;
}

TEST(Cable, TakesUpItsSlackAtTheClosedFormTimeAndHoldsThePeak) {
  // x = (v0 / w1) sin(w1 t) until x = s, t1 = asin(s w1 / v0) / w1; taut, the mass swings
  // about x_e = kc s / (kp + kc) at w2, so its peak is x_e + sqrt((s - x_e)^2 + (v1 / w2)^2).
  const double m = 8e5, kp = 4.93e7, kc = 2e8, s = 0.02, v0 = 0.4;
  const auto r = run(mass_with_cable(m, kp, kc, s, v0), quiet(1.0, 0.01), 0.01);
  const double w1 = std::sqrt(kp / m), w2 = std::sqrt((kp + kc) / m), t1 = std::asin(s * w1 / v0) / w1;
  const double v1 = v0 * std::cos(w1 * t1), xe = kc * s / (kp + kc);
  const double peak = xe + std::sqrt((s - xe) * (s - xe) + v1 * v1 / (w2 * w2));
  ASSERT_GE(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].kind, EventKind::kTaut);
  EXPECT_EQ(r.events[1].kind, EventKind::kSlack);
  BP_MEASURED("cable: taut at %.15f s (closed form %.15f), peak %.12e m (%.12e)", r.events[0].t_s, t1,
              r.deck_max_x_m, peak);
  EXPECT_NEAR(r.events[0].t_s, t1, 1e-12);
  EXPECT_NEAR(r.events[0].closing_speed_m_s, v1, 1e-12);
  EXPECT_NEAR(r.deck_max_x_m, peak, 1e-13);
  // Taut, x = x_e + (s - x_e) cos(w2 tau) + (v1 / w2) sin(w2 tau), symmetric about its peak:
  // slack again after 2 atan(v1 / (w2 (s - x_e))) / w2.
  EXPECT_NEAR(r.events[1].t_s - r.events[0].t_s, 2.0 * std::atan(v1 / (w2 * (s - xe))) / w2, 1e-12);
  // Slack on the other side: nothing resists but the pier, so the trough is the pier's own.
  EXPECT_NEAR(r.deck_min_x_m, -v0 / w1, 1e-12);
  EXPECT_LT(r.balance_error_rel, 1e-12);
}

TEST(Cable, IsAGapSpringFromItsFarEnd) {
  // Between two masses, a cable from a to b is a gap spring from b to a (u = x_b - x_a):
  // the same numbers, to the last bit, under every integrator.
  bp::model::Model m;
  m.masses = {{"deck", 8e5}, {"frame", 3e5}};
  m.deck = 0;
  m.ground_springs = {{0, 4.93e7, 4.93e7}, {1, 2e7, 2e7}};
  m.initial_x_m = {0.0, 0.0};
  m.initial_v_m_s = {-0.3, 0.4};
  auto cable = m, gap = m;
  cable.cables = {{0, 1, 0.01, 1e8, 3e5, bp::model::Side::kLeft}};
  gap.gaps = {{1, 0, 0.01, 1e8, 3e5, false, bp::model::Side::kLeft}};
  // (The cable's dashpot is damping, the gap's the equivalent damper's: compared apart.)
  for (auto integrator : {IntegratorKind::kWilsonTheta, IntegratorKind::kExact}) {
    const auto a = run(cable, quiet(2.0, 0.01), 0.01, integrator), b = run(gap, quiet(2.0, 0.01), 0.01, integrator);
    SCOPED_TRACE(bp::model::integrator_name(integrator));
    ASSERT_EQ(a.events.size(), b.events.size());
    ASSERT_GT(a.events.size(), 2u);
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      EXPECT_EQ(a.events[i].t_s, b.events[i].t_s);
      EXPECT_EQ(a.events[i].kind, i % 2 == 0 ? EventKind::kTaut : EventKind::kSlack);
    }
    EXPECT_EQ(a.history.x_m, b.history.x_m);
    EXPECT_EQ(a.energy.damping_J, b.energy.equivalent_damper_J);
  }
}

/// A mass on an elastic-perfectly-plastic spring under a constant ground acceleration
/// (a rectangular pulse as long as the analysis).
bp::model::Model epp_oscillator(double m, double k, double fy) {
  bp::model::Model model;
  model.masses = {{"deck", m}};
  model.deck = 0;
  model.plastic_springs = {{0, k, fy, 0.0, bp::model::Side::kRight}};
  model.initial_x_m = {0.0};
  model.initial_v_m_s = {0.0};
  return model;
}

TEST(ElastoPlasticSpring, YieldDriftAndUnloadingOfARectangularPulseToTheClosedForm) {
  // From rest under the force p = m A (a_g = -A), p < F_y < 2 p: elastic, x = (p/k)(1 - cos
  // w t), until k x = F_y at t_y = acos(1 - F_y / p) / w, v_y = (p/k) w sin(w t_y); then the
  // net force p - F_y < 0 stops it after (m v_y) / (F_y - p), a plastic drift of
  // m v_y^2 / (2 (F_y - p)), where it unloads (x_p = x - F_y/k) and swings elastically about
  // x_p + p/k with amplitude F_y/k - p/k: its peak is the unloading point.
  const double m = 8e5, k = 4.93e7, A = 2.0, p = m * A, fy = 1.5 * p;
  for (const double sign : {1.0, -1.0}) {
    const auto r = run(epp_oscillator(m, k, fy), constant_record(-sign * A, 2.0, 0.01), 0.01);
    const double w = std::sqrt(k / m), ty = std::acos(1.0 - fy / p) / w, vy = p / k * w * std::sin(w * ty);
    const double tu = ty + m * vy / (fy - p), drift = m * vy * vy / (2.0 * (fy - p)), xu = fy / k + drift;
    SCOPED_TRACE(sign > 0 ? "loaded in +x" : "loaded in -x");
    ASSERT_GE(r.events.size(), 2u);
    EXPECT_EQ(r.events[0].kind, EventKind::kYield);
    EXPECT_EQ(r.events[1].kind, EventKind::kUnload);
    EXPECT_EQ(r.events.size(), 2u) << "elastic after unloading: amplitude F_y/k - p/k < F_y/k";
    BP_MEASURED("EPP, pulse: yield at %.15f s (%.15f), unload at %.15f s (%.15f), drift %.12e m (%.12e)",
                r.events[0].t_s, ty, r.events[1].t_s, tu, r.deck_peak_abs_x_m - fy / k, drift);
    EXPECT_NEAR(r.events[0].t_s, ty, 1e-12);
    EXPECT_NEAR(r.events[1].t_s, tu, 1e-12);
    EXPECT_NEAR(r.events[0].closing_speed_m_s, sign * vy, 1e-12);
    EXPECT_NEAR(sign > 0 ? r.deck_max_x_m : -r.deck_min_x_m, xu, 1e-12);
    EXPECT_NEAR(r.deck_peak_time_s, tu, 1e-9);
    // The plastic work F_y x drift in its own bucket; the ledger closes.
    EXPECT_NEAR(r.energy.plastic_J, fy * drift, 1e-10 * fy * drift);
    EXPECT_LT(r.balance_error_rel, 1e-10);
    // After unloading, the elastic swing about x_p + p/k: the trough at x_u - 2 (F_y - p)/k.
    EXPECT_NEAR(sign > 0 ? r.deck_min_x_m : -r.deck_max_x_m, 0.0, 1e-15);  // (the start, x = 0)
    const auto& h = r.history;
    double trough = 1e300;
    for (std::size_t i = 0; i < h.t_s.size(); ++i)
      if (h.t_s[i] > tu) trough = std::min(trough, sign * h.x_m[i]);
    EXPECT_GE(trough, xu - 2.0 * (fy - p) / k - 1e-12);
  }
}

TEST(ElastoPlasticSpring, BetweenTwoFreeMassesItIsTheOscillatorOfTheirReducedMass) {
  // A hinge's sliding bearings: the spring between masses m1 (moving at v0) and m2 (at rest),
  // nothing to the ground. The stretch u = x1 - x2 is an elastic-perfectly-plastic
  // oscillator of mu = m1 m2 / (m1 + m2): it yields at u_y after asin(w u_y / v0) / w, at
  // v_y = sqrt(v0^2 - w^2 u_y^2), slides mu v_y^2 / 2 F_y (stopping after mu v_y / F_y, where
  // it unloads); the centre of mass moves on at m1 v0 / (m1 + m2).
  const double m1 = 8e5, m2 = 2e5, k = 5e7, fy = 2e5, v0 = 0.3;
  bp::model::Model m;
  m.masses = {{"deck", m1}, {"frame", m2}};
  m.deck = 0;
  m.plastic_springs = {{0, k, fy, 0.0, bp::model::Side::kRight}};
  m.plastic_springs[0].other = 1;
  m.initial_x_m = {0.0, 0.0};
  m.initial_v_m_s = {v0, 0.0};
  bp::integrate::SolverSettings s;
  s.integrator = IntegratorKind::kExact, s.dt_s = 0.01, s.record_history = true, s.track_extremes = true;
  const auto r = bp::integrate::simulate(m, quiet(2.0, 0.01), s);
  const double mu = m1 * m2 / (m1 + m2), w = std::sqrt(k / mu), uy = fy / k;
  const double ty = std::asin(w * uy / v0) / w, vy = std::sqrt(v0 * v0 - w * w * uy * uy);
  const double tu = ty + mu * vy / fy, drift = mu * vy * vy / (2.0 * fy);
  ASSERT_GE(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].kind, EventKind::kYield);
  EXPECT_EQ(r.events[1].kind, EventKind::kUnload);
  EXPECT_NEAR(r.events[0].t_s, ty, 1e-12);
  EXPECT_NEAR(r.events[1].t_s, tu, 1e-12);
  EXPECT_NEAR(r.events[0].closing_speed_m_s, vy, 1e-12);  // (the relative velocity)
  EXPECT_NEAR(r.plastic_offsets_m.at(0), drift, 1e-12);
  EXPECT_NEAR(r.energy.plastic_J, fy * drift, 1e-10 * fy * drift);
  const auto& h = r.history;
  const std::size_t last = h.t_s.size() - 1;
  EXPECT_NEAR((m1 * h.v_m_s[2 * last] + m2 * h.v_m_s[2 * last + 1]) / (m1 + m2), m1 * v0 / (m1 + m2), 1e-12);
  EXPECT_LT(r.balance_error_rel, 1e-10);
  BP_MEASURED("EPP between two masses: yield at %.15f s (%.15f), unload at %.15f s (%.15f), slide %.12e m (%.12e)",
              r.events[0].t_s, ty, r.events[1].t_s, tu, r.plastic_offsets_m.at(0), drift);
}

TEST(ElastoPlasticSpring, BelowHalfItsYieldForceAPulseLeavesItElastic) {
  const double m = 8e5, k = 4.93e7, A = 2.0, p = m * A;
  const auto r = run(epp_oscillator(m, k, 2.5 * p), constant_record(-A, 2.0, 0.01), 0.01);
  EXPECT_TRUE(r.events.empty());
  EXPECT_NEAR(r.deck_max_x_m, 2.0 * p / k, 1e-13);
  EXPECT_EQ(r.energy.plastic_J, 0.0);
}

TEST(ElastoPlasticSpring, CyclesUnderASineBalanceWithEveryIntegrator) {
  // Yield in both directions cycle after cycle: every integrator's ledger closes with the
  // plastic work in it, the exact one's to 1e-10, and the plastic work is at most F_y
  // times the distance travelled while yielding, which is at most the total travelled.
  const double m = 8e5, k = 4.93e7, fy = 3e5;
  for (auto integrator : {IntegratorKind::kExact, IntegratorKind::kWilsonTheta, IntegratorKind::kNewmark}) {
    const auto r = run(epp_oscillator(m, k, fy), sine(3.0, 1.0, 8.0, 0.005), 0.001, integrator);
    SCOPED_TRACE(bp::model::integrator_name(integrator));
    int yields = 0;
    for (const auto& e : r.events) yields += e.kind == EventKind::kYield;
    EXPECT_GT(yields, 6);
    EXPECT_GT(r.energy.plastic_J, 0.0);
    EXPECT_LT(r.balance_error_rel, integrator == IntegratorKind::kExact ? 1e-10 : 1e-4);
  }
}

TEST(ElastoPlasticSpring, TheKernelTakesItsStatesAsTheGeneralPathDoes) {
  // Yielding and elastic after a moved offset, the states run in the recurrence kernels
  // (their loads formed anew after each move, the constant force's work as a potential):
  // the same events, history, plastic work and balance as the general path's steps.
  const double m = 8e5, k = 4.93e7, fy = 3e5;
  // And a frame joined to it by a bearing (a coupled state: dense A), the deck closing a
  // gap spring to the ground.
  auto frame = epp_oscillator(m, k, fy);
  frame.masses.push_back({"frame", 2e5});
  frame.ground_springs = {{1, 5e6, 5e6}};
  frame.springs = {{0, 1, 2e6, 1e4}};
  frame.gaps = {{0, bp::model::kGround, 0.015, 2e8, 0.0, false, bp::model::Side::kRight}};
  frame.initial_x_m = {0.0, 0.0};
  frame.initial_v_m_s = {0.0, 0.0};
  for (const auto& model : {epp_oscillator(m, k, fy), frame}) {
    for (auto integrator : {IntegratorKind::kExact, IntegratorKind::kWilsonTheta, IntegratorKind::kNewmark}) {
      bp::integrate::SolverSettings s;
      s.integrator = integrator;
      s.dt_s = 0.0025;
      const auto g = sine(3.0, 1.0, 8.0, 0.005);
      const auto fast = bp::integrate::simulate(model, g, s);
      s.recurrence_kernel = false;
      const auto slow = bp::integrate::simulate(model, g, s);
      SCOPED_TRACE(std::string(bp::model::integrator_name(integrator)) + ", " +
                   std::to_string(model.masses.size()) + " masses");
      EXPECT_GT(fast.kernel_steps, fast.steps / 2);
      int yields = 0, closings = 0;
      for (const auto& e : slow.events) yields += e.kind == EventKind::kYield, closings += e.kind == EventKind::kClose;
      EXPECT_GT(yields, 6);
      if (model.masses.size() > 1) {
        EXPECT_GT(closings, 2);
      }
      BP_MEASURED("EPP on the kernel, %s, %zu masses: %ld of %ld steps by the kernel, %zu events (%d gap closings), plastic %.6e J",
                  bp::model::integrator_name(integrator), model.masses.size(), fast.kernel_steps, fast.steps,
                  fast.events.size(), closings, fast.energy.plastic_J);
      ASSERT_EQ(fast.events.size(), slow.events.size());
      for (std::size_t i = 0; i < fast.events.size(); ++i) {
        EXPECT_EQ(fast.events[i].kind, slow.events[i].kind);
        EXPECT_NEAR(fast.events[i].t_s, slow.events[i].t_s, 1e-9);
      }
      EXPECT_NEAR(fast.energy.plastic_J, slow.energy.plastic_J, 1e-9 * slow.energy.plastic_J);
      EXPECT_NEAR(fast.balance_error_rel, slow.balance_error_rel, 1e-9);
      EXPECT_NEAR(fast.deck_peak_abs_x_m, slow.deck_peak_abs_x_m, 1e-11);
      ASSERT_EQ(fast.history.x_m.size(), slow.history.x_m.size());
      for (std::size_t i = 0; i < fast.history.x_m.size(); ++i)
        ASSERT_NEAR(fast.history.x_m[i], slow.history.x_m[i], 1e-11) << "row " << i;
    }
  }
}

TEST(ElastoPlasticSpring, AnUnloadingInsideOneStepThatBothEndsMissIsFound) {
  // Yielding from the start (at its yield force, v0 = V > 0) under a_g = -F_y/m - s (t - t_c):
  // the net acceleration is s (t - t_c), so v = V + s ((t - t_c)^2 - t_c^2) / 2 dips to
  // -delta at t_c and turns back, below zero only for |t - t_c| < sqrt(2 delta / s), inside
  // one step whose ends both see v > 0. The spring unloads where v first reaches 0,
  // t_u = t_c - sqrt(2 delta / s): found by the kernel's bound on the rate's quadratic as
  // by the general path's dip search (no stiffness while yielding: every integrator exact).
  const double m = 1e5, k = 1e7, fy = 1e5, slope = 10.0, tc = 0.505, delta = 1e-5, dt = 0.01;
  const double V = 0.5 * slope * tc * tc - delta, tu = tc - std::sqrt(2.0 * delta / slope);
  auto model = epp_oscillator(m, k, fy);
  model.initial_x_m = {fy / k};
  model.initial_v_m_s = {V};
  bp::motion::GroundMotion g;
  g.source = "ramp";
  g.dt_s = dt;
  for (int i = 0; i <= 100; ++i) g.accel_m_s2.push_back(-fy / m - slope * (i * dt - tc));
  for (auto integrator : {IntegratorKind::kExact, IntegratorKind::kWilsonTheta, IntegratorKind::kNewmark}) {
    for (const bool kernel : {true, false}) {
      bp::integrate::SolverSettings s;
      s.integrator = integrator;
      s.dt_s = dt;
      s.recurrence_kernel = kernel;
      const auto r = bp::integrate::simulate(model, g, s);
      SCOPED_TRACE(std::string(bp::model::integrator_name(integrator)) + (kernel ? ", kernel" : ", general path"));
      ASSERT_GE(r.events.size(), 2u);
      EXPECT_EQ(r.events[0].kind, EventKind::kYield);
      EXPECT_NEAR(r.events[0].t_s, 0.0, 1e-12);
      EXPECT_EQ(r.events[1].kind, EventKind::kUnload);
      EXPECT_NEAR(r.events[1].t_s, tu, 1e-9);
      if (kernel) {
        EXPECT_GT(r.kernel_steps, 40);
      }
    }
  }
}

TEST(Assembly, BeyondSixtyFourStatesEachIsAssembledOnItsFirstVisit) {
  // The right gap as seven parallel gap springs of k/7 each (7 switch bits, 128 contact
  // states: assembled on first visit, bounds from every link at once) moves the deck as the
  // one gap of k does, to rounding, under a record.
  auto b = example_bridge();
  const auto one = bp::model::build_model(b, bp::model::ModelKind::kGapSpring);
  auto seven = one;
  const auto right = one.gaps[0];
  seven.gaps = {one.gaps[1]};  // the left gap
  for (int i = 0; i < 7; ++i) {
    auto g = right;
    g.stiffness_N_per_m = right.stiffness_N_per_m / 7.0;
    seven.gaps.push_back(g);
  }
  for (auto integrator : {IntegratorKind::kExact, IntegratorKind::kWilsonTheta}) {
    const auto a = run(one, record_10s(), 0.005, integrator), c = run(seven, record_10s(), 0.005, integrator);
    SCOPED_TRACE(bp::model::integrator_name(integrator));
    EXPECT_EQ(a.closures_right * 7, c.closures_right);
    EXPECT_EQ(a.closures_left, c.closures_left);
    EXPECT_NEAR(a.deck_peak_abs_x_m, c.deck_peak_abs_x_m, 1e-9 * a.deck_peak_abs_x_m);
    EXPECT_NEAR(a.energy.input_J, c.energy.input_J, 1e-8 * std::abs(a.energy.input_J));
    ASSERT_EQ(a.history.x_m.size(), c.history.x_m.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < a.history.x_m.size(); ++i) worst = std::max(worst, std::abs(a.history.x_m[i] - c.history.x_m[i]));
    EXPECT_LT(worst, 1e-9 * a.deck_peak_abs_x_m);
    EXPECT_GT(c.kernel_steps, c.steps / 2);
  }
}

}  // namespace
