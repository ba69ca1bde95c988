// The stepping loop allocates nothing: every allocation of an analysis is made before the
// first step or at an event, so an analysis four times as long, with the same events,
// makes exactly as many. Its own executable, because it replaces the global operator new.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "bridgepound/integrate/simulate.hpp"
#include "bridgepound/model/model.hpp"
#include "bridgepound/motion/ground_motion.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

namespace bp = bridgepound;

bp::model::BridgeSpec bridge() {
  bp::model::BridgeSpec b;
  b.deck_mass_kg = 8.0e5;
  b.pier_stiffness_N_per_m = 4.93e7;
  b.pier_damping_ratio = 0.05;
  bp::model::AbutmentSpec a;
  a.gap_m = 10.0;  // never closed: no event in any analysis
  a.stiffness_N_per_m = 1.5e8;
  a.tension_stiffness_N_per_m = 0.5e8;  // bilinear soil in model 2: its switches are checked
  a.mass_kg = 2.0e5;
  a.restitution = 0.6;
  a.equivalent_damping_N_s_per_m = 3.4e6;
  b.left = b.right = a;
  return b;
}

long allocations_of(const bp::model::Model& m, bp::model::IntegratorKind integrator, double duration_s) {
  bp::motion::GroundMotion g;
  g.source = "sine";
  g.dt_s = 0.01;
  const long n = static_cast<long>(duration_s / g.dt_s) + 1;
  for (long i = 0; i < n; ++i) g.accel_m_s2.push_back(0.5 * std::sin(2.0 * 3.141592653589793 * 1.3 * i * g.dt_s));
  bp::integrate::SolverSettings s;
  s.integrator = integrator;
  s.dt_s = 0.005;
  s.record_history = false;
  const long before = g_allocations.load();
  const auto r = bp::integrate::simulate(m, g, s);
  const long used = g_allocations.load() - before;
  EXPECT_TRUE(r.events.empty());
  EXPECT_GT(r.deck_peak_abs_x_m, 0.0);
  return used;
}

TEST(NoAllocation, StepsAllocateNothing) {
  for (auto kind : {bp::model::ModelKind::kGapSpring, bp::model::ModelKind::kClassicalImpact,
                    bp::model::ModelKind::kEquivalentDamper}) {
    const auto m = bp::model::build_model(bridge(), kind);
    for (auto integrator : {bp::model::IntegratorKind::kWilsonTheta, bp::model::IntegratorKind::kNewmark,
                            bp::model::IntegratorKind::kHht, bp::model::IntegratorKind::kExact}) {
      const long short_run = allocations_of(m, integrator, 10.0);
      const long long_run = allocations_of(m, integrator, 40.0);
      EXPECT_GT(short_run, 0) << "the counter works";
      EXPECT_EQ(short_run, long_run) << bp::model::model_name(kind) << ", "
                                     << bp::model::integrator_name(integrator) << ": 2000 and 8000 steps";
    }
  }
}

}  // namespace
