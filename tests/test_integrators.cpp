// The integrators: the exact one against closed forms, every one at second order on the
// linear oscillator, and every one converging to the exact one on the three models.

#include <cmath>
#include <numbers>

#include "bridgepound/core/error.hpp"
#include "bridgepound/report/verify.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
using bp::model::IntegratorKind;
constexpr double kPi = std::numbers::pi;

bp::integrate::RunResult run_with(const bp::model::Model& m, const bp::motion::GroundMotion& g, double dt,
                                  IntegratorKind kind, double beta = 0.25) {
  bp::integrate::SolverSettings s;
  s.integrator = kind;
  s.dt_s = dt;
  s.beta = beta;
  s.record_history = true;
  return bp::integrate::simulate(m, g, s);
}

TEST(ExactIntegrator, FreeVibrationToRoundingAtAnyStep) {
  const double zeta = 0.05, x0 = 0.01, v0 = 0.3;
  const auto m = linear_oscillator(zeta, x0, v0);
  const double w = std::sqrt(4.93e7 / 8.0e5), wd = w * std::sqrt(1 - zeta * zeta), T = 2 * kPi / w;
  for (double dt_r : {T / 7.3, T / 40.0, T / 400.0}) {
    const auto g = quiet(3 * T, dt_r);
    const auto r = run_with(m, g, dt_r, IntegratorKind::kExact);
    double err = 0.0, amp = std::hypot(x0, (v0 + zeta * w * x0) / wd);
    for (std::size_t i = 0; i < r.history.t_s.size(); ++i) {
      const double t = r.history.t_s[i];
      const double exact = std::exp(-zeta * w * t) * (x0 * std::cos(wd * t) + (v0 + zeta * w * x0) / wd * std::sin(wd * t));
      err = std::max(err, std::abs(r.history.x_m[i] - exact) / amp);
    }
    BP_MEASURED("exact integrator, free vibration at dt = T/%.1f: max error / amplitude %.2e", T / dt_r, err);
    EXPECT_LT(err, 1e-10) << dt_r;
    // The extremes fall inside steps: v = e^(-zeta w t) (v0 cos wd t + Q sin wd t) = 0 first
    // at wd t = atan(-v0 / Q), the largest x, and half a damped period later the smallest.
    const double b = (v0 + zeta * w * x0) / wd, Q = -zeta * w * b - x0 * wd;
    const double t_max = std::atan(-v0 / Q) / wd, t_min = t_max + kPi / wd;
    auto x_at = [&](double t) { return std::exp(-zeta * w * t) * (x0 * std::cos(wd * t) + b * std::sin(wd * t)); };
    BP_MEASURED("exact integrator, free vibration at dt = T/%.1f: extremes' errors / amplitude %.1e and %.1e, "
                "the largest's time %.1e s off",
                T / dt_r, (r.deck_max_x_m - x_at(t_max)) / amp, (r.deck_min_x_m - x_at(t_min)) / amp,
                r.deck_peak_time_s - t_max);
    EXPECT_NEAR(r.deck_max_x_m, x_at(t_max), 1e-13 * amp) << dt_r;
    EXPECT_NEAR(r.deck_min_x_m, x_at(t_min), 1e-13 * amp) << dt_r;
    EXPECT_NEAR(r.deck_peak_time_s, t_max, 1e-10 * T) << dt_r;
  }
}

TEST(ExactIntegrator, GapClosesAtTheClosedFormTime) {
  // The undamped deck leaves x = 0 at v0 towards its right gap g: x = (v0 / w) sin(w t), so
  // the gap closes at t* = asin(g w / v0) / w. The exact integrator's steps are exact, so the
  // located closing is t* to the location's own precision, at a coarse step and a fine one.
  auto b = example_bridge();
  b.pier_damping_ratio = 0.0;
  b.initial_deck_velocity_m_s = 0.3;
  const auto m = bp::model::build_model(b, bp::model::ModelKind::kGapSpring);
  const double w = std::sqrt(4.93e7 / 8.0e5), t_star = std::asin(0.025 * w / 0.3) / w;
  for (double dt : {0.01, 0.001}) {
    const auto r = run_with(m, quiet(0.5, 0.01), dt, IntegratorKind::kExact);
    ASSERT_FALSE(r.events.empty());
    const auto& e = r.events.front();
    EXPECT_EQ(e.kind, bp::integrate::EventKind::kClose);
    BP_MEASURED("exact integrator at dt %g: first closing at %.15f s, closed form %.15f s (%.1e s apart)", dt, e.t_s,
                t_star, e.t_s - t_star);
    // The location brackets the crossing to 4e-16 h, the rounding of t itself: a location
    // loosened even a hundred times shows here.
    EXPECT_NEAR(e.t_s, t_star, 1e-15) << dt;
  }
}

/// Chopra's Table 5.2.1 recurrence (Nigam-Jennings): exact for a load linear between
/// samples; written here from the textbook, apart from the library.
std::vector<double> nigam_jennings(double m, double k, double zeta, const std::vector<double>& p, double dt) {
  const double w = std::sqrt(k / m), wd = w * std::sqrt(1 - zeta * zeta), r = std::sqrt(1 - zeta * zeta);
  const double E = std::exp(-zeta * w * dt), s = std::sin(wd * dt), c = std::cos(wd * dt);
  const double A = E * (zeta / r * s + c), B = E * s / wd;
  const double C = (2 * zeta / (w * dt) + E * (((1 - 2 * zeta * zeta) / (wd * dt) - zeta / r) * s - (1 + 2 * zeta / (w * dt)) * c)) / k;
  const double D = (1 - 2 * zeta / (w * dt) + E * ((2 * zeta * zeta - 1) / (wd * dt) * s + 2 * zeta / (w * dt) * c)) / k;
  const double A1 = -E * w / r * s, B1 = E * (c - zeta / r * s);
  const double C1 = (-1 / dt + E * ((w / r + zeta / (dt * r)) * s + c / dt)) / k;
  const double D1 = (1 - E * (zeta / r * s + c)) / (k * dt);
  std::vector<double> u(p.size(), 0.0);
  double x = 0, v = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double xn = A * x + B * v + C * p[i] + D * p[i + 1];
    const double vn = A1 * x + B1 * v + C1 * p[i] + D1 * p[i + 1];
    x = xn, v = vn, u[i + 1] = x;
  }
  return u;
}

TEST(ExactIntegrator, HarmonicRecordMatchesNigamJenningsToRounding) {
  const double zeta = 0.05, m = 8.0e5, k = 4.93e7;
  const auto osc = linear_oscillator(zeta, 0.0, 0.0);
  const double T = 2 * kPi * std::sqrt(m / k), dt_r = T / 40.0;
  const auto g = sine(2.0, 1.1, 8.0, dt_r);
  std::vector<double> p;
  for (double a : g.accel_m_s2) p.push_back(-m * a);
  const auto ref = nigam_jennings(m, k, zeta, p, dt_r);
  double scale = 0.0;
  for (double u : ref) scale = std::max(scale, std::abs(u));
  for (int sub : {1, 4}) {
    const auto r = run_with(osc, g, dt_r / sub, IntegratorKind::kExact);
    double err = 0.0;
    for (std::size_t i = 0; i < ref.size(); ++i) err = std::max(err, std::abs(r.history.x_m[i * sub] - ref[i]) / scale);
    BP_MEASURED("exact integrator, sine record at dt = record dt / %d: max error against Nigam-Jennings %.2e", sub, err);
    EXPECT_LT(err, 1e-10) << sub;
  }
}

TEST(ExactIntegrator, NeedsStepsThatDivideTheRecord) {
  const auto m = linear_oscillator(0.05, 0.0, 0.1);
  EXPECT_THROW(run_with(m, quiet(1.0, 0.01), 0.003, IntegratorKind::kExact), bp::InputError);
  EXPECT_THROW(run_with(m, quiet(1.0, 0.01), 0.02, IntegratorKind::kExact), bp::InputError);
}

TEST(ExactIntegrator, ElCentroModel1IndependentOfTheStep) {
  BP_EL_CENTRO_OR_SKIP(g);
  const auto m = bp::model::build_model(example_bridge(), bp::model::ModelKind::kGapSpring);
  const auto a = run_with(m, g, 0.01, IntegratorKind::kExact), b = run_with(m, g, 0.001, IntegratorKind::kExact);
  BP_MEASURED("exact, model 1, El Centro: peak %.15g m (dt 0.01) and %.15g m (dt 0.001)", a.deck_peak_abs_x_m,
              b.deck_peak_abs_x_m);
  EXPECT_LT(std::abs(a.deck_peak_abs_x_m - b.deck_peak_abs_x_m), 1e-9 * b.deck_peak_abs_x_m);
  ASSERT_EQ(a.events.size(), b.events.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.events.size(); ++i) worst = std::max(worst, std::abs(a.events[i].t_s - b.events[i].t_s));
  BP_MEASURED("exact, model 1, El Centro: %zu closing/opening times agree within %.2e s", a.events.size(), worst);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(b.balance_error_rel, 1e-9);
}

TEST(ExactIntegrator, ElCentroModel2IndependentOfTheStep) {
  BP_EL_CENTRO_OR_SKIP(g);
  const auto m = bp::model::build_model(example_bridge(), bp::model::ModelKind::kClassicalImpact);
  const auto a = run_with(m, g, 0.01, IntegratorKind::kExact), b = run_with(m, g, 0.001, IntegratorKind::kExact);
  EXPECT_LT(std::abs(a.deck_peak_abs_x_m - b.deck_peak_abs_x_m), 1e-9 * b.deck_peak_abs_x_m);
  EXPECT_LT(std::abs(a.final_deck_energy_J - b.final_deck_energy_J), 1e-8 * b.final_deck_energy_J);
  EXPECT_EQ(a.impacts_left + a.impacts_right, b.impacts_left + b.impacts_right);
}

struct Method {
  const char* name;
  IntegratorKind kind;
  double beta;
};

class EveryIntegrator : public ::testing::TestWithParam<Method> {};

TEST_P(EveryIntegrator, FreeVibrationAtSecondOrder) {
  const auto m = linear_oscillator(0.0, 0.0, 0.2);
  const double w = std::sqrt(4.93e7 / 8.0e5), T = 2 * kPi / w;
  auto err = [&](double dt) {
    const auto r = run_with(m, quiet(2 * T, dt), dt, GetParam().kind, GetParam().beta);
    double e = 0;
    for (std::size_t i = 0; i < r.history.t_s.size(); ++i)
      e = std::max(e, std::abs(r.history.x_m[i] - 0.2 / w * std::sin(w * r.history.t_s[i])) / (0.2 / w));
    return e;
  };
  const double e1 = err(T / 100), e2 = err(T / 200), e3 = err(T / 400);
  EXPECT_GE(e1 / e2, 3.5);
  EXPECT_GE(e2 / e3, 3.5);
}

INSTANTIATE_TEST_SUITE_P(Integrators, EveryIntegrator,
                         ::testing::Values(Method{"WilsonTheta", IntegratorKind::kWilsonTheta, 0.25},
                                           Method{"NewmarkAverage", IntegratorKind::kNewmark, 0.25},
                                           Method{"NewmarkLinear", IntegratorKind::kNewmark, 1.0 / 6.0},
                                           Method{"Hht", IntegratorKind::kHht, 0.25}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Verify, EveryIntegratorConvergesToTheExactOneAtSecondOrder) {
  BP_EL_CENTRO_OR_SKIP(g);
  const auto rows = bp::report::verify(example_bridge(), g, 7);
  ASSERT_EQ(rows.size(), 12u);
  for (const auto& r : rows) {
    BP_MEASURED("verify: %-18s %-32s peak order %.2f, final deck energy order %.2f", r.model.c_str(),
                r.integrator.c_str(), r.peak_order, r.energy_order);
    EXPECT_GE(r.peak_order, 1.8) << r.model << " " << r.integrator;
    EXPECT_GE(r.energy_order, 1.8) << r.model << " " << r.integrator;
  }
}

}  // namespace

TEST(Events, AContactShallowerThanAnyStepEndIsFoundInsideTheStep) {
  // The undamped deck from x = 0 at v0 = (g + d) omega peaks d past its right gap, inside a
  // step whose ends are both 1e-8 m short of it: the general path finds the dip on the
  // step's cubic (its depth d far above the 1e-13 m tolerance) and locates the closing at
  // the closed form's asin(g omega / v0) / omega; a peak d short of the gap closes nothing.
  auto b = example_bridge();
  b.pier_damping_ratio = 0.0;
  const double gap = b.right.gap_m, w = std::sqrt(b.pier_stiffness_N_per_m / b.deck_mass_kg);
  for (const bool kernel : {false, true})
    for (const double d : {1e-11, 3e-11, -1e-11}) {
      b.initial_deck_velocity_m_s = (gap + d) * w;
      bp::integrate::SolverSettings s;
      s.integrator = IntegratorKind::kExact;
      s.dt_s = 0.01;
      s.record_history = false;
      s.recurrence_kernel = kernel;
      const auto r = bp::integrate::simulate(bp::model::build_model(b, bp::model::ModelKind::kGapSpring), quiet(0.4, 0.01), s);
      SCOPED_TRACE(std::string(kernel ? "kernel" : "general path") + ", d = " + std::to_string(d));
      EXPECT_NEAR(r.deck_max_x_m, gap + d, 1e-15);
      if (d < 0.0) {
        EXPECT_EQ(r.closures_right, 0);
        continue;
      }
      ASSERT_EQ(r.closures_right, 1);
      const double t_close = std::asin(gap * w / b.initial_deck_velocity_m_s) / w;
      // (At a closing speed of omega sqrt(2 g d), 5e-6 m/s, the tolerance is 2e-8 s.)
      EXPECT_NEAR(r.events.front().t_s, t_close, 1e-7);
    }
}
