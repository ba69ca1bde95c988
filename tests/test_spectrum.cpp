// The response spectrum (include/bridgepound/motion/spectrum.hpp) against a closed form,
// against the engine's exact integrator on the same oscillator, and against Chopra's
// textbook values for the 1559-point El Centro record.

#include <cmath>
#include <filesystem>
#include <numbers>

#include "bridgepound/core/error.hpp"
#include "bridgepound/motion/spectrum.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;

TEST(Spectrum, AStepOfGroundAccelerationPeaksAtTheClosedFormInsideAStep) {
  // From rest under a_g = -A from t = 0 (the record's first sample too): u = (A / w^2) (1 -
  // e^{-zeta w t} (cos w_d t + zeta / r sin w_d t)), whose first peak, at t = pi / w_d, is
  // (A / w^2) (1 + e^{-zeta pi / r}), the largest; dt 0.01 puts it inside a step.
  bp::motion::GroundMotion g;
  g.source = "step";
  g.dt_s = 0.01;
  g.accel_m_s2.assign(501, -2.0);
  for (const double zeta : {0.0, 0.02, 0.05, 0.2}) {
    for (const double T : {0.137, 0.5, 1.0}) {
      const auto sp = bp::motion::response_spectrum(g, zeta, {T});
      const double w = 2.0 * std::numbers::pi / T, r = std::sqrt(1.0 - zeta * zeta);
      const double peak = 2.0 / (w * w) * (1.0 + std::exp(-zeta * std::numbers::pi / r));
      SCOPED_TRACE(testing::Message() << "zeta " << zeta << ", T " << T);
      EXPECT_NEAR(sp[0].sd_m, peak, 1e-13 * peak);
      if (zeta > 0.0) {  // (undamped, every peak is the first's)
        EXPECT_NEAR(sp[0].peak_time_s, std::numbers::pi / (w * r), 1e-8);
      }
      EXPECT_NEAR(sp[0].psa_m_s2, w * w * sp[0].sd_m, 1e-15 * sp[0].psa_m_s2);
    }
  }
}

TEST(Spectrum, EqualsTheEnginesExactIntegratorOnTheSameOscillator) {
  // One mass on a spring k = m w^2 and a dashpot 2 zeta m w, from rest: the engine's exact
  // integrator, its peaks located inside the steps, gives the same peak to 1e-10.
  const auto g = record_10s();
  for (const double T : {0.3, 1.0, 2.5}) {
    const double zeta = 0.05, m = 1000.0, w = 2.0 * std::numbers::pi / T;
    bp::model::Model model;
    model.masses = {{"deck", m}};
    model.deck = 0;
    model.ground_springs = {{0, m * w * w, m * w * w}};
    model.ground_dashpots = {{0, 2.0 * zeta * m * w}};
    model.initial_x_m = {0.0};
    model.initial_v_m_s = {0.0};
    bp::integrate::SolverSettings s;
    s.integrator = bp::model::IntegratorKind::kExact;
    s.dt_s = g.dt_s;
    s.record_history = false;
    const auto r = bp::integrate::simulate(model, g, s);
    const auto sp = bp::motion::response_spectrum(g, zeta, {T});
    BP_MEASURED("spectrum against the exact engine, T = %g s: Sd %.15e m, engine %.15e m", T, sp[0].sd_m,
                r.deck_peak_abs_x_m);
    EXPECT_NEAR(sp[0].sd_m, r.deck_peak_abs_x_m, 1e-10 * r.deck_peak_abs_x_m) << "T = " << T;
  }
}

TEST(Spectrum, TheTextbookElCentroRecordGivesChoprasDisplacements) {
  // The 1559-point El Centro record at zeta = 2 %: D = 2.675, 5.968 and 7.467 in at
  // T = 0.5, 1 and 2 s from the same recurrence at the samples (bridges-literature.md §5.2,
  // which recalls Chopra's printed 2.67, 5.97 and 7.47 in). The peak inside the steps can
  // only add to the samples' peak, and (u near its peak a cosine of w t) by at most about
  // (w dt)^2 / 8 of it.
  const std::string path = shared_motion("elcentro-1940-ns-1559pts-dt002.at2");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent: skipped";
  bp::motion::MotionRequest req;
  req.source = path;
  const auto g = bp::motion::read_motion(req);
  const double in = 0.0254;
  const double expected[] = {2.675, 5.968, 7.467};
  const auto sp = bp::motion::response_spectrum(g, 0.02, {0.5, 1.0, 2.0});
  for (int i = 0; i < 3; ++i) {
    BP_MEASURED("El Centro 1559 points, zeta 2 %%, T = %g s: D = %.4f in (at the samples: %.3f)", sp[i].period_s,
                sp[i].sd_m / in, expected[i]);
    EXPECT_GE(sp[i].sd_m / in, expected[i] - 0.0005);
    const double w_dt = 2.0 * std::numbers::pi / sp[i].period_s * g.dt_s;
    EXPECT_LE(sp[i].sd_m / in, expected[i] * (1.0 + w_dt * w_dt / 8.0));
  }
}

TEST(Spectrum, BadDampingAndPeriodsAreRefused) {
  const auto g = synthetic_10s();
  EXPECT_THROW(bp::motion::response_spectrum(g, -0.1, {1.0}), bp::InputError);
  EXPECT_THROW(bp::motion::response_spectrum(g, 1.0, {1.0}), bp::InputError);
  EXPECT_THROW(bp::motion::response_spectrum(g, 0.05, {0.0}), bp::InputError);
  EXPECT_THROW(bp::motion::response_spectrum(g, 0.05, {std::nan("")}), bp::InputError);
}

}  // namespace
