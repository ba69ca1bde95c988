// Model 1 (gap-spring) with Wilson's theta method: closed forms, the method's own period
// error, convergence order with many gap closings, and the energy balance.

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <numbers>

#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
constexpr double kPi = std::numbers::pi;

double period(const bp::model::Model& m) {
  return 2.0 * kPi * std::sqrt(m.masses[0].mass_kg / m.ground_springs[0].stiffness_pos_N_per_m);
}

/// Relative period elongation of Wilson's theta method (total form) for an undamped
/// oscillator at dt/T, from the eigenvalues of its one-step amplification matrix on
/// (x, v, a). Derived independently of the library (Bathe, 9.2.3 and 9.4).
double wilson_period_elongation(double dt_over_t, double theta) {
  const double w = 2.0 * kPi, h = dt_over_t, th = theta * h;
  // x(t+th) from the effective equation; a(t+h) = a + (a_th - a)/theta, etc.
  Eigen::Matrix3d A;
  for (int col = 0; col < 3; ++col) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    s(col) = 1.0;  // (x, v, a)
    const double a0 = 6.0 / (th * th), a2 = 6.0 / th;
    const double x_th = (a0 * s(0) + a2 * s(1) + 2.0 * s(2)) / (w * w + a0);
    const double a_th = a0 * (x_th - s(0)) - a2 * s(1) - 2.0 * s(2);
    const double a1 = s(2) + (a_th - s(2)) / theta;
    const double v1 = s(1) + h / 2.0 * (a1 + s(2));
    const double x1 = s(0) + h * s(1) + h * h / 6.0 * (a1 + 2.0 * s(2));
    A.col(col) << x1, v1, a1;
  }
  Eigen::EigenSolver<Eigen::Matrix3d> eig(A);
  double phase = 0.0;
  for (int i = 0; i < 3; ++i) phase = std::max(phase, std::abs(std::arg(eig.eigenvalues()(i))));
  const double t_numerical = 2.0 * kPi * h / phase;
  return t_numerical - 1.0;
}

double free_vibration_error(double dt_over_t, double* elongation_measured = nullptr) {
  const double v0 = 0.2;
  const auto m = linear_oscillator(0.0, 0.0, v0);
  const double T = period(m), w = 2.0 * kPi / T, dt = T * dt_over_t;
  const auto r = run(m, quiet(2.0 * T, dt), dt, true);
  double err = 0.0;
  const double amp = v0 / w;
  for (std::size_t i = 0; i < r.history.t_s.size(); ++i) {
    const double t = r.history.t_s[i];
    err = std::max(err, std::abs(r.history.x_m[i] - amp * std::sin(w * t)) / amp);
  }
  if (elongation_measured) {
    // The second upward zero crossing of v... use displacement crossings: x goes
    // through zero downward at T/2 and upward at T (numerically later by the elongation).
    double t_cross = 0.0;
    for (std::size_t i = 1; i < r.history.t_s.size(); ++i) {
      const double xa = r.history.x_m[i - 1], xb = r.history.x_m[i];
      if (xa < 0.0 && xb >= 0.0 && r.history.t_s[i] > 0.75 * T) {
        t_cross = r.history.t_s[i - 1] + (r.history.t_s[i] - r.history.t_s[i - 1]) * (-xa) / (xb - xa);
        break;
      }
    }
    *elongation_measured = t_cross / T - 1.0;
  }
  return err;
}

TEST(Model1LinearOscillator, FreeVibrationMatchesClosedFormAtSecondOrder) {
  const double e200 = free_vibration_error(1.0 / 200.0);
  const double e400 = free_vibration_error(1.0 / 400.0);
  const double e800 = free_vibration_error(1.0 / 800.0);
  BP_MEASURED("free vibration, max error / amplitude over 2 periods: dt=T/200 %.3e, T/400 %.3e, T/800 %.3e "
              "(ratios %.2f, %.2f)", e200, e400, e800, e200 / e400, e400 / e800);
  EXPECT_LT(e200, 3e-3);
  EXPECT_GE(e200 / e400, 3.5);
  EXPECT_GE(e400 / e800, 3.5);
}

TEST(Model1LinearOscillator, PeriodElongationIsWilsonsOwn) {
  const double predicted = wilson_period_elongation(1.0 / 200.0, 1.4);
  EXPECT_NEAR(predicted, 1.8e-4, 0.2e-4);  // the textbook figure for theta = 1.4 at dt/T = 1/200
  double measured = 0.0;
  free_vibration_error(1.0 / 200.0, &measured);
  BP_MEASURED("period elongation at dt = T/200: predicted %.4e, measured %.4e", predicted, measured);
  // Zero crossings are interpolated linearly between steps: that adds O(dt^2) of its own,
  // far below the elongation at this step.
  EXPECT_NEAR(measured, predicted, 0.1 * predicted);
}

TEST(Model1LinearOscillator, DampedFreeVibration) {
  const double zeta = 0.05, x0 = 0.01;
  const auto m = linear_oscillator(zeta, x0, 0.0);
  const double T = period(m), w = 2.0 * kPi / T, wd = w * std::sqrt(1.0 - zeta * zeta);
  const double dt = T / 400.0;
  const auto r = run(m, quiet(2.0 * T, dt), dt, true);
  double err = 0.0;
  for (std::size_t i = 0; i < r.history.t_s.size(); ++i) {
    const double t = r.history.t_s[i];
    const double exact = x0 * std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t));
    err = std::max(err, std::abs(r.history.x_m[i] - exact) / x0);
  }
  EXPECT_LT(err, 1.5e-3);
  // All the energy put in at t = 0 ends in the dashpot or stays in the oscillator.
  EXPECT_LT(r.balance_error_rel, 1e-4);
}

double harmonic_error(double dt_over_t) {
  // m x'' + c x' + k x = -m A sin(W t), started on the steady state so no transient.
  const double zeta = 0.05, A = 2.0;
  auto probe = linear_oscillator(zeta);
  const double T = period(probe), w = 2.0 * kPi / T;
  const double W = 0.8 * w, r = W / w;
  const double D = 1.0 / std::sqrt((1 - r * r) * (1 - r * r) + (2 * zeta * r) * (2 * zeta * r));
  const double X = A / (w * w) * D, phi = std::atan2(2 * zeta * r, 1 - r * r);
  auto xp = [&](double t) { return -X * std::sin(W * t - phi); };
  auto vp = [&](double t) { return -X * W * std::cos(W * t - phi); };
  const auto m = linear_oscillator(zeta, xp(0.0), vp(0.0));
  const double dt = T * dt_over_t;
  const double duration = 4.0 * 2.0 * kPi / W;
  const auto g = sine(A, W / (2 * kPi), duration, dt);
  const auto res = run(m, g, dt, true);
  double err = 0.0;
  for (std::size_t i = 0; i < res.history.t_s.size(); ++i)
    err = std::max(err, std::abs(res.history.x_m[i] - xp(res.history.t_s[i])) / X);
  return err;
}

TEST(Model1LinearOscillator, HarmonicSteadyStateMatchesClosedFormAtSecondOrder) {
  const double e200 = harmonic_error(1.0 / 200.0);
  const double e400 = harmonic_error(1.0 / 400.0);
  const double e800 = harmonic_error(1.0 / 800.0);
  BP_MEASURED("harmonic steady state, max error / amplitude: dt=T/200 %.3e, T/400 %.3e, T/800 %.3e", e200, e400,
              e800);
  EXPECT_LT(e200, 3e-3);
  EXPECT_GE(e200 / e400, 3.5);
  EXPECT_GE(e400 / e800, 3.5);
}

struct Series {
  std::vector<double> dt, peak_err, energy_err, balance;
  std::vector<int> closures;
};

// Model 1's abutment force is continuous at a closing, so even a switch deferred to the
// step end costs only O(dt^2) per closing; the first-order penalty of unlocated events is
// shown on Model 2's impacts (test_model2.cpp).
Series el_centro_series(const bp::motion::GroundMotion& g, bool locate) {
  const auto m = bp::model::build_model(example_bridge(), bp::model::ModelKind::kGapSpring);
  const double dt0 = 0.005;
  const auto ref = run(m, g, dt0 / 64.0, false, locate);
  Series s;
  for (int k = 0; k <= 4; ++k) {
    const double dt = dt0 / std::pow(2.0, k);
    const auto r = run(m, g, dt, false, locate);
    s.dt.push_back(dt);
    s.peak_err.push_back(std::abs(r.deck_peak_abs_x_m - ref.deck_peak_abs_x_m));
    s.energy_err.push_back(std::abs(r.final_deck_energy_J - ref.final_deck_energy_J));
    s.balance.push_back(r.balance_error_rel);
    s.closures.push_back(r.closures_left * 1000 + r.closures_right);
  }
  s.closures.push_back(ref.closures_left * 1000 + ref.closures_right);
  return s;
}

TEST(Model1ElCentro, PeakAndEnergyConvergeAtSecondOrderWithManyClosures) {
  BP_EL_CENTRO_OR_SKIP(g);
  const Series s = el_centro_series(g, true);
  BP_MEASURED("El Centro 10 s, dt 0.005..0.0003125 against dt 0.005/64: slope of peak error %.2f, of final deck "
              "energy error %.2f; closings %d left, %d right at every dt",
              loglog_slope(s.dt, s.peak_err), loglog_slope(s.dt, s.energy_err), s.closures.front() / 1000,
              s.closures.front() % 1000);
  for (std::size_t i = 0; i < s.dt.size(); ++i)
    BP_MEASURED("  dt %.6g: peak error %.3e m, energy error %.3e J, balance %.3e", s.dt[i], s.peak_err[i],
                s.energy_err[i], s.balance[i]);
  EXPECT_GE(loglog_slope(s.dt, s.peak_err), 1.8);
  EXPECT_GE(loglog_slope(s.dt, s.energy_err), 1.8);
  for (int c : s.closures) EXPECT_EQ(c, s.closures.front());
  EXPECT_GT(s.closures.front() % 1000 + s.closures.front() / 1000, 4);  // many closures
}

TEST(Model1ElCentro, BalanceErrorSmallAndSecondOrder) {
  BP_EL_CENTRO_OR_SKIP(g);
  const Series s = el_centro_series(g, true);
  BP_MEASURED("balance_error_rel at dt 0.005: %.3e; slope %.2f", s.balance[0], loglog_slope(s.dt, s.balance));
  EXPECT_LT(s.balance[0], 2e-3);  // dt = 0.005 s
  EXPECT_GE(loglog_slope(s.dt, s.balance), 1.8);
}

TEST(Model1ElCentro, EnergyLedgerHoldsAtEveryOutputStep) {
  const auto g = record_10s();
  const auto m = bp::model::build_model(example_bridge(), bp::model::ModelKind::kGapSpring);
  const auto r = run(m, g, 0.0025, true);
  double emax = 0.0;
  for (const auto& e : r.history.energy) emax = std::max(emax, std::abs(e.input_J));
  for (const auto& e : r.history.energy) ASSERT_LT(std::abs(e.residual_J()), 1e-3 * emax);
  // Model 1 has no impacts and no damper.
  EXPECT_EQ(r.energy.impact_dissipated_J, 0.0);
  EXPECT_EQ(r.energy.equivalent_damper_J, 0.0);
  EXPECT_GT(r.energy.damping_J, 0.0);
}

TEST(Model1Events, ClosingsAreLocatedOnTheGap) {
  const auto g = record_10s();
  const auto m = bp::model::build_model(example_bridge(), bp::model::ModelKind::kGapSpring);
  const auto r = run(m, g, 0.005, true);
  int closes = 0;
  for (const auto& e : r.events) {
    if (e.kind != bp::integrate::EventKind::kClose) continue;
    ++closes;
    // Event times are not on the step grid: they were located inside the step.
    const double s = e.t_s / 0.005;
    EXPECT_GT(std::abs(s - std::round(s)), 1e-9);
  }
  EXPECT_EQ(closes, r.closures_left + r.closures_right);
}

}  // namespace
