// Elastomeric bearings on the abutments' seats (and at hinges): their stiffness n G A / h_rt,
// a bearing that does not slide is a spring beside the pier, one that slides at mu N makes
// the pier and bearing together the bilinear pier it is, its friction work its own; and the
// keys' errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bridgepound/export/opensees.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/run/frames_response.hpp"
#include "bridgepound/run/response.hpp"
#include "bridgepound/run/run.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
using bp::model::ModelKind;

constexpr const char* kBridge = R"(
[deck]
mass = 8.0e5
[pier]
stiffness = 4.0e7
damping_ratio = 0.05
[abutments]
gap = 0.05
stiffness = 1.5e8
mass = 2.0e5
restitution = 0.6
[motion]
source = "builtin:synthetic"
scale = 3.0
duration = 10.0
[analysis]
dt = 0.005
)";

bp::model::BridgeSpec parse(const std::string& text) { return bp::io::parse_bridge(text, "bearings.toml"); }

std::string error_of(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const bp::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Bearings, TheirStiffnessIsNGAOverTheRubber) {
  // 4 pads of 18 x 24 in, G = 100 psi, 3 in of rubber: k = 4 G A / h_rt.
  const auto b = parse(replace_once(kBridge, "restitution = 0.6",
                                    "restitution = 0.6\nbearing_shear_modulus = \"100 psi\"\nbearing_area = \"432 in^2\"\n"
                                    "bearing_rubber_thickness = \"3 in\"\nbearing_count = 4"));
  ASSERT_TRUE(b.left.bearing && b.right.bearing);
  const double psi = 4.4482216152605 / (0.0254 * 0.0254), area = 432 * 0.0254 * 0.0254, h = 3 * 0.0254;
  EXPECT_NEAR(b.left.bearing->stiffness_N_per_m, 4 * 100 * psi * area / h, 1e-6);
  EXPECT_NEAR(b.left.bearing->stiffness_N_per_m / (4448.2216152605 / 0.0254), 57.6, 1e-9);  // 4 x 0.1 ksi x 432 / 3 kip/in
  EXPECT_FALSE(b.left.bearing->slip_force_N);
}

TEST(Bearings, ThatDoNotSlideAreSpringsBesideThePier) {
  // k_b on each seat: the deck is on k_p + 2 k_b, models 1 and 2 alike.
  const auto with = parse(replace_once(kBridge, "restitution = 0.6", "restitution = 0.6\nbearing_stiffness = 1.0e7"));
  auto without = parse(kBridge);
  without.pier_stiffness_N_per_m = 6.0e7;
  without.pier_damping_ratio.reset();
  without.pier_damping_N_s_per_m = with.pier_damping();  // (the ratio is on the pier alone)
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact}) {
    const auto a = bp::run::analyze(with, kind, false), c = bp::run::analyze(without, kind, false);
    EXPECT_NEAR(a.result.deck_max_x_m, c.result.deck_max_x_m, 1e-9 * c.result.deck_peak_abs_x_m);
    EXPECT_NEAR(a.result.deck_min_x_m, c.result.deck_min_x_m, 1e-9 * c.result.deck_peak_abs_x_m);
    const auto p = bp::run::response(a);
    ASSERT_TRUE(p.left.bearing);
    EXPECT_NEAR(p.left.bearing->force_N, 1.0e7 * a.result.deck_peak_abs_x_m, 1e-6);
    EXPECT_LT(a.result.balance_error_rel, 1e-10);
  }
}

TEST(Bearings, ThatSlideMakeThePierBilinearAndKeepTheirFrictionWork) {
  // An elastic pier k_p beside a bearing k_b sliding at mu N is the bilinear pier of initial
  // stiffness k_p + k_b, post-yield k_p (b = k_p / (k_p + k_b)), yielding at
  // mu N (k_p + k_b) / k_b: bridgepound builds that one as the same two springs.
  const double kp = 4.0e7, kb = 6.0e7, slip = 0.2 * 1.2e6;
  const auto with = parse(replace_once(
      kBridge, "[motion]", "[abutments.right]\nbearing_stiffness = 6.0e7\nbearing_friction = 0.2\nbearing_normal_force = 1.2e6\n[motion]"));
  ASSERT_TRUE(with.right.bearing && with.right.bearing->slip_force_N && !with.left.bearing);
  auto bilinear = parse(kBridge);
  bilinear.pier_stiffness_N_per_m = kp + kb;
  bilinear.pier_law = bp::model::PierLaw::kBilinear;
  bilinear.pier_post_yield_ratio = kp / (kp + kb);
  bilinear.pier_yield_force_N = slip * (kp + kb) / kb;
  bilinear.pier_damping_ratio.reset();
  bilinear.pier_damping_N_s_per_m = with.pier_damping();
  const auto a = bp::run::analyze(with, ModelKind::kGapSpring, false);
  const auto c = bp::run::analyze(bilinear, ModelKind::kGapSpring, false);
  EXPECT_NEAR(a.result.deck_max_x_m, c.result.deck_max_x_m, 1e-9 * c.result.deck_peak_abs_x_m);
  EXPECT_NEAR(a.result.deck_min_x_m, c.result.deck_min_x_m, 1e-9 * c.result.deck_peak_abs_x_m);
  EXPECT_NEAR(a.result.energy.plastic_J, c.result.energy.plastic_J, 1e-9 * c.result.energy.plastic_J);
  const auto p = bp::run::response(a);
  ASSERT_TRUE(p.right.bearing);
  EXPECT_TRUE(p.right.bearing->slid);
  EXPECT_EQ(p.right.bearing->force_N, slip);
  EXPECT_NEAR(p.right.bearing->plastic_work_J, a.result.energy.plastic_J, 1e-9 * a.result.energy.plastic_J);
  EXPECT_NEAR(p.right.bearing->slip_m, c.result.plastic_offsets_m.at(0), 1e-9);
  EXPECT_LT(a.result.balance_error_rel, 1e-10);
}

TEST(Bearings, TheirKeysSayWhatIsWrong) {
  auto has = [](const std::string& err, const std::string& what) { EXPECT_NE(err.find(what), std::string::npos) << err; };
  has(error_of(replace_once(kBridge, "restitution = 0.6", "restitution = 0.6\nbearing_stiffness = 1e7\nbearing_area = 0.2")),
      "not both");
  has(error_of(replace_once(kBridge, "restitution = 0.6", "restitution = 0.6\nbearing_area = 0.2")),
      "abutments.bearing_shear_modulus");
  has(error_of(replace_once(kBridge, "restitution = 0.6", "restitution = 0.6\nbearing_stiffness = 1e7\nbearing_friction = 0.1")),
      "bearing_normal_force");
  has(error_of(replace_once(kBridge, "restitution = 0.6", "restitution = 0.6\nbearing_count = 0\nbearing_stiffness = 1e7")),
      "bearing_count");
  has(error_of(replace_once(kBridge, "restitution = 0.6", "restitution = 0.6\nbearing_shear_modulus = \"100 kip\"")),
      "bearing_shear_modulus");
}

constexpr const char* kTwoFrames = R"(
[[frames]]
mass = 8.0e5
[frames.pier]
stiffness = 4.0e7
[[frames]]
mass = 5.0e5
[frames.pier]
stiffness = 9.0e7
[[hinges]]
gap = 5.0
stiffness = 1e9
bearing_stiffness = 2.0e7
[abutments]
gap = 5.0
stiffness = 1.5e8
bearing_stiffness = 1.0e7
[motion]
source = "builtin:synthetic"
duration = 10.0
[analysis]
dt = 0.005
)";

TEST(Bearings, AtAHingeTheyJoinTheFrames) {
  // A spring k_b between the frames (it does not slide), and each end frame's seat bearings a
  // spring to the ground; the run balances.
  const auto b = parse(kTwoFrames);
  ASSERT_TRUE(b.hinges[0].bearing);
  const auto m = bp::model::build_model(b, ModelKind::kGapSpring);
  ASSERT_EQ(m.springs.size(), 1u);
  EXPECT_EQ(m.springs[0].stiffness_N_per_m, 2.0e7);
  EXPECT_EQ(m.ground_springs.size(), 4u);  // two bents, two seats' bearings
  const auto a = bp::run::analyze(b, ModelKind::kGapSpring, false);
  EXPECT_LT(a.result.balance_error_rel, 1e-10);
  // Sliding at mu N: an elastic-perfectly-plastic spring between the frames, reported.
  const auto sliding = parse(replace_once(kTwoFrames, "bearing_stiffness = 2.0e7",
                                          "bearing_stiffness = 2.0e7\nbearing_friction = 0.1\nbearing_normal_force = 1e6"));
  const auto ms = bp::model::build_model(sliding, ModelKind::kGapSpring);
  EXPECT_TRUE(ms.springs.empty());
  ASSERT_EQ(ms.plastic_springs.size(), 1u);
  EXPECT_EQ(ms.plastic_springs[0].other, ms.plastic_springs[0].dof + 1);
  EXPECT_EQ(ms.plastic_springs[0].yield_force_N, 1e5);
  const auto as = bp::run::analyze(sliding, ModelKind::kGapSpring, false);
  EXPECT_LT(as.result.balance_error_rel, 1e-10);
  const auto fr = bp::run::frames_response(as);
  ASSERT_TRUE(fr.hinges[0].bearing);
  const auto& hb = *fr.hinges[0].bearing;
  EXPECT_EQ(hb.slip_force_N.value_or(0.0), 1e5);
  EXPECT_TRUE(hb.slid);
  EXPECT_EQ(hb.force_N, 1e5);
  const auto label = std::find(ms.labels.begin(), ms.labels.end(), "hinge_1_bearing");
  ASSERT_NE(label, ms.labels.end());
  EXPECT_GT(hb.plastic_work_J, 0.0);
  EXPECT_EQ(hb.plastic_work_J, as.result.plastic_work_J.at(static_cast<std::size_t>(label - ms.labels.begin())));
  // It is the whole plastic work here (the bents are elastic): the ledger's.
  EXPECT_NEAR(hb.plastic_work_J, as.result.energy.plastic_J, 1e-9 * as.result.energy.plastic_J);
}

TEST(Bearings, TheExportWritesThem) {
  const auto b = parse(replace_once(
      kBridge, "[motion]", "[abutments.right]\nbearing_stiffness = 6.0e7\nbearing_friction = 0.2\nbearing_normal_force = 1.2e6\n[motion]"));
  bp::opensees::Options o;
  const std::string tcl = bp::opensees::script(b, ModelKind::kGapSpring, bp::run::read_record(b), o);
  EXPECT_NE(tcl.find("uniaxialMaterial ElasticPP 5 60000000.0 0.004\n"), std::string::npos) << tcl.substr(0, 4000);
  const std::string frames = bp::opensees::script(parse(kTwoFrames), ModelKind::kGapSpring, bp::run::read_record(parse(kTwoFrames)), o);
  EXPECT_NE(frames.find("uniaxialMaterial Elastic"), std::string::npos);
  EXPECT_NE(frames.find("hinge_1's bearings"), std::string::npos);
}

}  // namespace
