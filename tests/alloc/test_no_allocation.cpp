// The stepping loop allocates nothing: every allocation of an analysis is made before the
// first step or at an event, so an analysis four times as long, with the same events,
// makes exactly as many. Its own executable, because it replaces the global operator new.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "../support.hpp"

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

/// The example bridge with gaps that never close (no event in any analysis) and bilinear
/// soil in model 2 (its switches are checked every step).
bp::model::BridgeSpec bridge() {
  auto b = bptest::example_bridge();
  for (auto* a : {&b.left, &b.right})
    a->gap_m = 10.0, a->tension_stiffness_N_per_m = 0.5e8, a->equivalent_damping_N_s_per_m = 2e6;
  return b;
}

long allocations_of(const bp::model::Model& m, bp::model::IntegratorKind integrator, double duration_s) {
  const auto g = bptest::sine(0.5, 1.3, duration_s, 0.01);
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
