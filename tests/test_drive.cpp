// An element pushed through a deformation path (integrate::drive, `bridgepound
// hysteresis`): each law's branches against their closed forms, the loop's dissipated
// energy against the area it encloses, and the elements of a bridge file by name.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/integrate/drive.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/model/model.hpp"

namespace {

namespace bp = bridgepound;
using bp::integrate::DrivenPath;
using bp::integrate::EventKind;
using bp::model::kGround;

bp::model::Model one_dof() {
  bp::model::Model m;
  m.masses = {{"u", 1.0}};
  m.initial_x_m = {0.0}, m.initial_v_m_s = {0.0};
  return m;
}

/// 0 -> +A -> -A -> 0 for each amplitude, n points a quarter.
std::vector<double> cycles(const std::vector<double>& amps, int n) {
  std::vector<double> u{0.0};
  for (const double a : amps)
    for (const double to : {a, 0.0, -a, 0.0}) {
      const double from = u.back();
      for (int j = 1; j <= n; ++j) u.push_back(from + (to - from) * j / n);
    }
  return u;
}

std::vector<bp::integrate::DrivenPoint> events_of(const DrivenPath& p) {
  std::vector<bp::integrate::DrivenPoint> e;
  for (const auto& q : p.points)
    if (q.event) e.push_back(q);
  return e;
}

TEST(Drive, ElasticPerfectlyPlasticSpringYieldsAndUnloadsWhereItsLawSays) {
  const double k = 2.0e7, fy = 3.0e5, uy = fy / k, a = 4.0 * uy;
  auto m = one_dof();
  m.plastic_springs.push_back({0, k, fy, 0.0, bp::model::Side::kRight, -1});
  // 7 points a quarter: the yield points fall between path points.
  const DrivenPath p = bp::integrate::drive(m, cycles({a, a}, 7));
  const auto ev = events_of(p);
  ASSERT_EQ(ev.size(), 9u);
  // Yield at u_y; unload at +A; yield again at A - 2 u_y; unload at -A; yield at
  // -A + 2 u_y on the way back to 0 (an elastic range of 2 u_y), and so on.
  const double at[] = {uy, a, a - 2.0 * uy, -a, -a + 2.0 * uy, a, a - 2.0 * uy, -a, -a + 2.0 * uy};
  for (std::size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(ev[i].kind, i % 2 == 0 ? EventKind::kYield : EventKind::kUnload) << i;
    EXPECT_NEAR(ev[i].u_m, at[i], 1e-15) << i;
    EXPECT_NEAR(std::abs(ev[i].force_N), fy, 1e-9 * fy) << i;
  }
  // Every path point's force from the law: elastic k (u - x_p) within +-F_y.
  for (const auto& q : p.points) EXPECT_LE(std::abs(q.force_N), fy * (1.0 + 1e-12));
  // Two full cycles back to u = 0, yielding there: the plastic offset moved by A - u_y, then
  // 2 A - 2 u_y three times, then A - 2 u_y, and the stored energy is F_y^2 / 2k.
  const double loop = 4.0 * fy * (a - uy);  // one steady cycle's area
  const double first = loop - fy * uy;       // the virgin first cycle's, to where the path ends
  const double f_end = p.points.back().force_N;
  EXPECT_NEAR(p.stored_J, 0.5 * f_end * f_end / k, 1e-9 * loop);
  EXPECT_NEAR(p.plastic_J, first + loop, 1e-9 * loop);
}

TEST(Drive, BilinearPierHardensKinematically) {
  bp::model::PierSpec pier;
  pier.stiffness_N_per_m = 1.0e7;
  pier.law = bp::model::PierLaw::kBilinear;
  pier.yield_force_N = 2.0e5;
  pier.post_yield_ratio = 0.05;
  bp::model::BridgeSpec b;
  b.set_pier(pier);
  b.left.gap_m = b.right.gap_m = 1.0;
  b.left.stiffness_N_per_m = b.right.stiffness_N_per_m = 1e8;
  const auto m = bp::model::element_model(b, "pier");
  const double k = 1.0e7, fy = 2.0e5, r = 0.05, uy = fy / k, a = 5.0 * uy;
  const DrivenPath p = bp::integrate::drive(m, cycles({a}, 9));
  const auto ev = events_of(p);
  ASSERT_EQ(ev.size(), 5u);
  EXPECT_NEAR(ev[0].u_m, uy, 1e-15);
  EXPECT_NEAR(ev[1].force_N, fy + r * k * (a - uy), 1e-9 * fy);  // on the hardening branch at +A
  EXPECT_NEAR(ev[2].u_m, a - 2.0 * uy, 1e-15);                   // an elastic range of 2 u_y
  EXPECT_NEAR(ev[2].force_N, fy + r * k * (a - uy) - 2.0 * fy, 1e-9 * fy);
  EXPECT_NEAR(ev[3].force_N, -(fy + r * k * (a - uy)), 1e-9 * fy);  // symmetric at -A
  EXPECT_NEAR(ev[4].u_m, -a + 2.0 * uy, 1e-15);
  // The (1 - r) part's loop, less its virgin first yield (over A - u_y): dissipated.
  const double fp = (1.0 - r) * fy;
  EXPECT_NEAR(p.plastic_J, 4.0 * fp * (a - uy) - fp * uy, 1e-9 * fy * a);
}

TEST(Drive, YieldingBackfillKeepsItsSetAndClosesAtTheGrownGap) {
  const double k = 3.0e8, cap = 6.0e6, gap = 0.025, uy = cap / k, a = gap + 3.0 * uy;
  auto m = one_dof();
  m.gaps.push_back({0, kGround, gap, k, 0.0, false, bp::model::Side::kRight, cap});
  // Out to A, back to 0, then to a smaller amplitude that still passes the first gap but not
  // the grown one, then far enough to close it again.
  std::vector<double> path{0.0, a, 0.0, gap + 1.5 * uy, 0.0, a + uy};
  const DrivenPath p = bp::integrate::drive(m, path);
  const auto ev = events_of(p);
  ASSERT_EQ(ev.size(), 6u);
  const double set = a - gap - uy;  // the plastic set after the first push
  EXPECT_EQ(ev[0].kind, EventKind::kClose);
  EXPECT_NEAR(ev[0].u_m, gap, 1e-15);
  EXPECT_EQ(ev[1].kind, EventKind::kYield);
  EXPECT_NEAR(ev[1].u_m, gap + uy, 1e-15);
  EXPECT_EQ(ev[2].kind, EventKind::kUnload);
  EXPECT_NEAR(ev[2].u_m, a, 1e-15);
  EXPECT_EQ(ev[3].kind, EventKind::kOpen);
  EXPECT_NEAR(ev[3].u_m, gap + set, 1e-15);
  // gap + 1.5 u_y < gap + set: the grown gap does not close on the way; the last push does.
  EXPECT_EQ(ev[4].kind, EventKind::kClose);
  EXPECT_NEAR(ev[4].u_m, gap + set, 1e-15);
  EXPECT_EQ(ev[5].kind, EventKind::kYield);
  EXPECT_NEAR(ev[5].u_m, a, 1e-15);
  EXPECT_NEAR(p.points.back().force_N, cap, 1e-9 * cap);
  EXPECT_NEAR(p.plastic_J, cap * (set + uy), 1e-9 * cap * a);  // P times the whole set
  EXPECT_NEAR(p.stored_J, 0.5 * cap * uy, 1e-9 * cap * a);     // at P, still yielding
}

TEST(Drive, RestrainerTakesUpItsSlackYieldsAndComesBackSlacker) {
  bp::model::BridgeSpec b = bp::io::load_bridge_file(BRIDGEPOUND_SOURCE_DIR "/examples/two-frame-bridge.toml");
  const auto& r = *b.hinges.at(0).restrainer;
  const auto m = bp::model::element_model(b, "hinge_restrainer");
  const double uy = *r.yield_force_N / r.stiffness_N_per_m, a = r.slack_m + 2.0 * uy;
  const DrivenPath p = bp::integrate::drive(m, cycles({a, a}, 11));
  const auto ev = events_of(p);
  ASSERT_EQ(ev.size(), 6u);
  EXPECT_EQ(ev[0].kind, EventKind::kTaut);
  EXPECT_NEAR(ev[0].u_m, r.slack_m, 1e-15);
  EXPECT_EQ(ev[1].kind, EventKind::kYield);
  EXPECT_NEAR(ev[1].u_m, r.slack_m + uy, 1e-15);
  EXPECT_EQ(ev[2].kind, EventKind::kUnload);
  EXPECT_NEAR(ev[2].u_m, a, 1e-15);
  EXPECT_EQ(ev[3].kind, EventKind::kSlack);
  EXPECT_NEAR(ev[3].u_m, a - uy, 1e-15);
  // The second cycle: taut again at the grown slack, a - u_y, elastic up to a.
  EXPECT_EQ(ev[4].kind, EventKind::kTaut);
  EXPECT_NEAR(ev[4].u_m, a - uy, 1e-15);
  EXPECT_EQ(ev[5].kind, EventKind::kSlack);
  EXPECT_NEAR(ev[5].u_m, a - uy, 1e-15);
  EXPECT_NEAR(p.plastic_J, *r.yield_force_N * uy, 1e-9 * *r.yield_force_N * a);
  // Compression does nothing to a cable.
  for (const auto& q : p.points)
    if (q.u_m < r.slack_m) {
      EXPECT_EQ(q.force_N, 0.0);
    }
}

TEST(Drive, NamesTheElementsABridgeHasAndRefusesWhatItCannotDrive) {
  const bp::model::BridgeSpec b = bp::io::load_bridge_file(BRIDGEPOUND_SOURCE_DIR "/examples/two-frame-bridge.toml");
  EXPECT_THROW(bp::model::element_model(b, "pier"), bp::InputError);  // (frames have their own names)
  try {
    bp::model::element_model(b, "bearing_left");
    FAIL() << "no bearings in the example";
  } catch (const bp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame_1, frame_2, abutment_left, abutment_right, hinge, hinge_restrainer"),
              std::string::npos)
        << e.what();
  }
  auto two = one_dof();
  two.masses.push_back({"v", 1.0});
  two.initial_x_m.push_back(0.0), two.initial_v_m_s.push_back(0.0);
  EXPECT_THROW(bp::integrate::drive(two, std::vector<double>{0.0, 1.0}), bp::InputError);
  EXPECT_THROW(bp::integrate::drive(one_dof(), std::vector<double>{0.0}), bp::InputError);
}

}  // namespace

namespace {

TEST(Drive, ABackfillWithoutDamageRecoversItsSetWhenPulledBack) {
  const double k = 3.0e8, cap = 6.0e6, gap = 0.025, uy = cap / k, a = gap + 3.0 * uy;
  auto m = one_dof();
  m.gaps.push_back({0, kGround, gap, k, 0.0, false, bp::model::Side::kRight, cap});
  m.gaps.back().recovers = true;
  const double set = a - gap - uy;  // 0.04 after the first push
  // Out to A; back to where the force is 0 and on, part of the set recovered, turning at
  // gap + set / 2; in again (closing at once, at the zero-force point where it turned);
  // out past the original gap; in again to close at the original gap.
  const double turn = gap + 0.5 * set;
  std::vector<double> path{0.0, a, turn, a - 0.5 * set, 0.0, gap + uy};
  const DrivenPath p = bp::integrate::drive(m, path);
  const auto ev = events_of(p);
  ASSERT_EQ(ev.size(), 7u);
  EXPECT_EQ(ev[0].kind, EventKind::kClose);
  EXPECT_NEAR(ev[0].u_m, gap, 1e-15);
  EXPECT_EQ(ev[1].kind, EventKind::kYield);
  EXPECT_EQ(ev[2].kind, EventKind::kUnload);
  EXPECT_NEAR(ev[2].u_m, a, 1e-15);
  EXPECT_EQ(ev[3].kind, EventKind::kOpen);  // its force at 0: it recovers from here
  EXPECT_NEAR(ev[3].u_m, gap + set, 1e-15);
  EXPECT_EQ(ev[4].kind, EventKind::kClose);  // where the path turns, at what is left of the set
  EXPECT_NEAR(ev[4].u_m, turn, 1e-15);
  // In to a - set/2 = turn + u_y: elastic from the zero-force point where it turned, at the
  // capacity there.
  const auto in = std::find_if(p.points.begin(), p.points.end(), [](const auto& q) { return q.path_index == 3 && !q.event; });
  ASSERT_NE(in, p.points.end());
  EXPECT_NEAR(in->u_m, turn + uy, 1e-15);
  EXPECT_NEAR(in->force_N, cap, 1e-9 * cap);
  EXPECT_EQ(ev[5].kind, EventKind::kOpen);  // out again: recovering to the original gap and past it
  EXPECT_EQ(ev[6].kind, EventKind::kClose);  // in again: it closes at the original gap
  EXPECT_NEAR(ev[6].u_m, gap, 1e-15);
  EXPECT_NEAR(p.points.back().force_N, cap, 1e-9 * cap);
  // The work: P over the first push's set; nothing is done while it recovers.
  EXPECT_NEAR(p.plastic_J, cap * set, 1e-9 * cap * a);
}

}  // namespace

namespace {

/// The hyperbolic fill of OpenSees' recommended values for a 1.68 m backwall, 10 m wide.
bp::model::GapSpring hyperbolic_fill(double gap) {
  const double kmax = 20.3e6 * 10.0, fult = 326e3 * 10.0, rf = 0.7;
  bp::model::GapSpring g{0, kGround, gap, kmax, 0.0, false, bp::model::Side::kRight, fult};
  const auto fit = bp::model::hyperbolic_fit(kmax, rf, fult);
  g.envelope_m = fit.d_m, g.envelope_N = fit.force_N;
  g.unload_stiffness_N_per_m = kmax;
  return g;
}

TEST(Drive, TheHyperbolicFitInterpolatesTheHyperbolaWithinAHalfPercentOfFult) {
  const double kmax = 20.3e6, fult = 326e3, rf = 0.7;
  const auto fit = bp::model::hyperbolic_fit(kmax, rf, fult);
  ASSERT_EQ(static_cast<int>(fit.d_m.size()), bp::model::kHyperbolicSegments + 1);
  for (std::size_t i = 0; i + 1 < fit.d_m.size(); ++i)
    EXPECT_NEAR(fit.force_N[i], fit.d_m[i] / (1.0 / kmax + rf * fit.d_m[i] / fult), 1e-9 * fult) << i;
  EXPECT_NEAR(fit.force_N[fit.d_m.size() - 2], 0.95 * fult / rf, 1e-9 * fult);  // where it ends
  EXPECT_LT(fit.max_error_N, 0.0055 * fult);
  EXPECT_GT(fit.max_error_N, 0.001 * fult);  // (a fit, not the hyperbola: the docs say how far)
  std::printf("[ MEASURED ] hyperbolic fit (K %.4g N/m, F_ult %.4g N, R_f %.2f): %d segments to d = %.4f m, within %.3g N (%.4f F_ult)\n",
              kmax, fult, rf, bp::model::kHyperbolicSegments, fit.end_m, fit.max_error_N, fit.max_error_N / fult);
}

TEST(Drive, AHyperbolicFillLoadsOnItsEnvelopeUnloadsAtKurAndComesBackWhereItLeft) {
  const double gap = 0.0254;
  auto m = one_dof();
  m.gaps.push_back(hyperbolic_fill(gap));
  const auto& g = m.gaps[0];
  const double d1 = 0.03, kur = g.unload_stiffness_N_per_m;
  const double f1 = bp::model::envelope_force(g, d1), set = d1 - f1 / kur;
  // In to d1, out to half the way back to the set, in to d1 + 0.02, out past the set, in past
  // d1 + 0.02 again.
  std::vector<double> path;
  auto leg = [&](double to, int n) {
    const double from = path.empty() ? 0.0 : path.back();
    for (int j = path.empty() ? 0 : 1; j <= n; ++j) path.push_back(from + (to - from) * j / n);
  };
  leg(gap + d1, 37), leg(gap + 0.5 * (d1 + set), 7), leg(gap + d1 + 0.02, 23), leg(gap, 11), leg(gap + d1 + 0.04, 29);
  const DrivenPath p = bp::integrate::drive(m, path);
  const auto ev = events_of(p);
  ASSERT_EQ(ev.size(), 7u);
  EXPECT_EQ(ev[0].kind, EventKind::kClose);
  EXPECT_NEAR(ev[0].u_m, gap, 1e-15);
  EXPECT_EQ(ev[1].kind, EventKind::kUnload);
  EXPECT_NEAR(ev[1].u_m, gap + d1, 1e-15);
  EXPECT_EQ(ev[2].kind, EventKind::kYield);  // back on the envelope where it left it
  EXPECT_NEAR(ev[2].u_m, gap + d1, 1e-15);
  EXPECT_NEAR(ev[2].force_N, f1, 1e-9 * f1);
  const double d2 = d1 + 0.02, f2 = bp::model::envelope_force(g, d2), set2 = d2 - f2 / kur;
  EXPECT_EQ(ev[3].kind, EventKind::kUnload);
  EXPECT_EQ(ev[4].kind, EventKind::kOpen);  // at the set: the gap has grown by it
  EXPECT_NEAR(ev[4].u_m, gap + set2, 1e-15);
  EXPECT_EQ(ev[5].kind, EventKind::kClose);
  EXPECT_NEAR(ev[5].u_m, gap + set2, 1e-15);
  EXPECT_EQ(ev[6].kind, EventKind::kYield);
  EXPECT_NEAR(ev[6].u_m, gap + d2, 1e-15);
  // Every path point's force: the envelope's on it, K_ur's line off it, never tension.
  for (const auto& q : p.points) {
    const double d = q.u_m - gap;
    EXPECT_GE(q.force_N, 0.0);
    EXPECT_LE(q.force_N, bp::model::envelope_force(g, d) * (1.0 + 1e-12) + 1e-6);
  }
  const double d3 = d1 + 0.04, f3 = bp::model::envelope_force(g, d3);
  EXPECT_NEAR(p.points.back().force_N, f3, 1e-9 * f3);
  // Its plastic work: the envelope's area to the largest closure less what K_ur gives back.
  EXPECT_NEAR(p.plastic_J, bp::model::envelope_work(g, d3) - 0.5 * f3 * f3 / kur, 1e-9 * f3 * d3);
  EXPECT_NEAR(p.stored_J, 0.5 * f3 * f3 / kur, 1e-9 * f3 * d3);
}

}  // namespace
