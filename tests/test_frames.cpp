// A bridge of several frames ([[frames]], [[hinges]]): the source study's bridge written as
// one frame means exactly what it means; uncoupled frames are each the one-frame bridge; a
// restrainer's slack take-up, its yield and the growth of its slack, and a hinge impact
// against their closed forms; the two-frame example's energy balance under El Centro with
// each element's plastic work its own; and what the file refuses.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/calibrate/calibrate.hpp"
#include "bridgepound/export/opensees.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/run/frames_response.hpp"
#include "bridgepound/run/run.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
using bp::model::ModelKind;

std::string example_text() { return slurp(std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-frame-bridge.toml"); }

bp::model::BridgeSpec parse(const std::string& text) {
  return bp::io::parse_bridge(text, "frames.toml", {}, std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples");
}

/// The error parse gives for `text`, or "" for none.
std::string error_of(const std::string& text, ModelKind kind = ModelKind::kGapSpring) {
  try {
    const auto b = parse(text);
    (void)bp::model::build_model(b, kind);
  } catch (const bp::InputError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kSourceStudy = R"(
[deck]
mass = 8.0e5
[pier]
stiffness = 4.93e7
damping_ratio = 0.05
[abutments]
gap = 0.025
stiffness = 1.5e8
mass = 2.0e5
restitution = 0.6
equivalent_damping_ratio = 0.2
[motion]
source = "builtin:synthetic"
duration = 10.0
[analysis]
dt = 0.01
)";

TEST(Frames, OneFrameIsTheSourceStudysBridgeToTheLastBit) {
  const std::string one = replace_once(kSourceStudy, "[deck]\nmass = 8.0e5\n[pier]", "[[frames]]\nmass = 8.0e5\n[frames.pier]");
  ASSERT_NE(one.find("[[frames]]"), std::string::npos);
  const auto a = parse(kSourceStudy), b = parse(one);
  EXPECT_TRUE(b.frames.empty());  // read as [deck] and [pier]
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact, ModelKind::kEquivalentDamper}) {
    const auto ra = bp::run::analyze(a, kind).result, rb = bp::run::analyze(b, kind).result;
    ASSERT_EQ(ra.history.x_m.size(), rb.history.x_m.size());
    EXPECT_TRUE(ra.history.x_m == rb.history.x_m) << bp::model::model_name(kind);
    EXPECT_TRUE(ra.history.v_m_s == rb.history.v_m_s) << bp::model::model_name(kind);
    EXPECT_EQ(ra.energy.deck_impact_loss_J, rb.energy.deck_impact_loss_J);
    EXPECT_EQ(ra.events.size(), rb.events.size());
  }
}

constexpr const char* kTwoFrames = R"(
[[frames]]
name = "west"
mass = 8.0e5
[frames.pier]
stiffness = 4.93e7
damping_ratio = 0.05
[[frames]]
name = "east"
mass = 5.0e5
[frames.pier]
stiffness = 9.0e7
damping_ratio = 0.03
[[hinges]]
gap = 0.05
stiffness = 1.0e9
restitution = 0.7
[abutments]
gap = 0.025
stiffness = 1.5e8
mass = 2.0e5
restitution = 0.6
[motion]
source = "builtin:synthetic"
duration = 10.0
[analysis]
dt = 0.005
)";

TEST(Frames, UncoupledFramesAreEachTheOneFrameBridge) {
  // Gaps that never close: each frame is an oscillator on its bent, the one-frame bridge with
  // its mass and bent (that one by the recurrence kernels, the frames by the general step).
  std::string text = replace_once(kTwoFrames, "gap = 0.05", "gap = 5.0");
  text = replace_once(text, "gap = 0.025", "gap = 5.0");
  const auto two = parse(text);
  ASSERT_EQ(two.frames.size(), 2u);
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact}) {
    const auto a = bp::run::analyze(two, kind, false);
    const auto p = bp::run::frames_response(a);
    for (std::size_t i = 0; i < 2; ++i) {
      auto one = parse(kSourceStudy);
      one.deck_mass_kg = two.frames[i].mass_kg;
      one.set_pier(two.frames[i].pier);
      one.left.gap_m = one.right.gap_m = 5.0;
      one.analysis.dt_s = 0.005;
      const auto r = bp::run::analyze(one, kind, false).result;
      EXPECT_NEAR(p.frames[i].max_x_m, r.deck_max_x_m, 1e-9 * r.deck_peak_abs_x_m) << i;
      EXPECT_NEAR(p.frames[i].min_x_m, r.deck_min_x_m, 1e-9 * r.deck_peak_abs_x_m) << i;
    }
    EXPECT_EQ(p.hinges[0].engagements, 0);
    EXPECT_LT(a.result.balance_error_rel, 1e-10);
  }
}

/// The exact integrator at dt.
bp::integrate::RunResult run_exact(const bp::model::Model& m, const bp::motion::GroundMotion& g, double dt) {
  bp::integrate::SolverSettings s;
  s.integrator = bp::model::IntegratorKind::kExact;
  s.dt_s = dt;
  s.record_history = false;
  return bp::integrate::simulate(m, g, s);
}

/// Two free masses (no bent, no ground motion), the second moving away at v0, joined by a
/// restrainer (labelled 0) with slack s.
bp::model::Model restrainer_pair(double m1, double m2, double v0, double slack, double k, double fy) {
  bp::model::Model m;
  m.masses = {{"one", m1}, {"two", m2}};
  m.frames = {0, 1};
  m.labels = {"restrainer"};
  bp::model::GapSpring c;
  c.a = 1, c.b = 0, c.gap_m = slack, c.stiffness_N_per_m = k, c.capacity_N = fy, c.label = 0, c.cable = true;
  m.gaps = {c};
  m.initial_x_m = {0.0, 0.0};
  m.initial_v_m_s = {0.0, v0};
  return m;
}

TEST(Frames, ARestrainerTakesUpItsSlackAsTheClosedFormSays) {
  // Taut at t1 = s / v0; then the pair's stretch is (v0 / w) sin(w (t - t1)), w = sqrt(k / mu),
  // mu = m1 m2 / (m1 + m2); slack again at t1 + pi / w, the relative velocity reversed.
  const double m1 = 8e5, m2 = 5e5, v0 = 0.3, s = 0.02, k = 5e7;
  const double mu = m1 * m2 / (m1 + m2), w = std::sqrt(k / mu), t1 = s / v0;
  const auto r = run_exact(restrainer_pair(m1, m2, v0, s, k, 0.0), quiet(1.0, 0.01), 0.01);
  ASSERT_GE(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].kind, bp::integrate::EventKind::kTaut);
  EXPECT_EQ(r.events[0].element, 0);
  EXPECT_NEAR(r.events[0].t_s, t1, 1e-10);
  EXPECT_EQ(r.events[1].kind, bp::integrate::EventKind::kSlack);
  EXPECT_NEAR(r.events[1].t_s, t1 + std::numbers::pi / w, 1e-9);
  // "deck" and "abut" are the element's left and right ends: the stretch rate reversed.
  EXPECT_NEAR(r.events[1].abut_v_after_m_s - r.events[1].deck_v_after_m_s, -v0, 1e-9);
  EXPECT_EQ(r.engagements.at(0), 1);
  EXPECT_LT(r.balance_error_rel, 1e-12);
}

TEST(Frames, AYieldingRestrainerKeepsTheElongationAsSlack) {
  // Yield at the stretch F_y / k with relative speed w_y = sqrt(v0^2 - (w F_y / k)^2); at F_y
  // the pair decelerates at F_y / mu, so the cable yields by mu w_y^2 / (2 F_y): its slack
  // grows by that, its plastic work F_y times that; it then unloads and goes slack with the
  // relative speed w F_y / k.
  const double m1 = 8e5, m2 = 5e5, v0 = 0.3, s = 0.02, k = 5e7, fy = 0.5e6;
  const double mu = m1 * m2 / (m1 + m2), w = std::sqrt(k / mu), t1 = s / v0;
  const double wy2 = v0 * v0 - std::pow(w * fy / k, 2), grow = mu * wy2 / (2.0 * fy);
  ASSERT_GT(wy2, 0.0);
  const auto r = run_exact(restrainer_pair(m1, m2, v0, s, k, fy), quiet(1.0, 0.01), 0.01);
  ASSERT_GE(r.events.size(), 4u);
  using K = bp::integrate::EventKind;
  EXPECT_EQ(r.events[0].kind, K::kTaut);
  EXPECT_EQ(r.events[1].kind, K::kYield);
  EXPECT_NEAR(r.events[1].t_s, t1 + std::asin(w * fy / k / v0) / w, 1e-9);
  EXPECT_EQ(r.events[2].kind, K::kUnload);
  EXPECT_NEAR(r.events[2].t_s, r.events[1].t_s + mu * std::sqrt(wy2) / fy, 1e-9);
  EXPECT_EQ(r.events[3].kind, K::kSlack);
  EXPECT_NEAR(r.events[3].abut_v_after_m_s - r.events[3].deck_v_after_m_s, -w * fy / k, 1e-9);
  EXPECT_NEAR(r.gap_sets_m.at(0), grow, 1e-12);
  EXPECT_NEAR(r.plastic_work_J.at(0), fy * grow, 1e-9 * fy * grow);
  EXPECT_NEAR(r.energy.plastic_J, fy * grow, 1e-9 * fy * grow);
  EXPECT_LT(r.balance_error_rel, 1e-12);
}

TEST(Frames, AHingeImpactIsNewtonsBetweenTheFrames) {
  // Frame 1 at v0 toward frame 2 at rest across gap g: they meet at g / v0; after it
  // v1 = v0 (m1 - e m2) / (m1 + m2), v2 = v0 m1 (1 + e) / (m1 + m2); the frames lose what
  // the impact dissipates, (1 - e^2) mu v0^2 / 2.
  const double m1 = 8e5, m2 = 5e5, v0 = 0.4, g = 0.03, e = 0.7;
  bp::model::Model m;
  m.kind = ModelKind::kClassicalImpact;
  m.masses = {{"one", m1}, {"two", m2}};
  m.frames = {0, 1};
  m.labels = {"hinge"};
  m.impacts = {{0, 1, g, e, bp::model::Side::kRight, 0}};
  m.initial_x_m = {0.0, 0.0};
  m.initial_v_m_s = {v0, 0.0};
  const auto r = run_exact(m, quiet(0.5, 0.01), 0.01);
  ASSERT_EQ(r.events.size(), 1u);
  const auto& ev = r.events[0];
  EXPECT_EQ(ev.element, 0);
  EXPECT_NEAR(ev.t_s, g / v0, 1e-12);
  EXPECT_NEAR(ev.deck_v_after_m_s, v0 * (m1 - e * m2) / (m1 + m2), 1e-12);
  EXPECT_NEAR(ev.abut_v_after_m_s, v0 * m1 * (1 + e) / (m1 + m2), 1e-12);
  const double lost = (1 - e * e) * m1 * m2 / (m1 + m2) * v0 * v0 / 2;
  EXPECT_NEAR(ev.dissipated_J, lost, 1e-9 * lost);
  EXPECT_NEAR(r.energy.deck_impact_loss_J, lost, 1e-9 * lost);
  EXPECT_EQ(r.engagements.at(0), 1);
  EXPECT_EQ(r.impacts_left + r.impacts_right, 0);  // (labelled elements count per label)
}

TEST(Frames, TheTwoFrameExampleBalancesUnderElCentroWithEachPlasticWorkItsOwn) {
  const std::string path = shared_motion("elcentro-1940-ns-1559pts-dt002.at2");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "El Centro record absent (" << path << "): skipped";
  std::string text = replace_once(example_text(), "source = \"builtin:synthetic\"", "source = \"" + path + "\"");
  text = replace_once(text, "scale = 1.5", "scale = 1.0");
  text = replace_once(text, "duration = 20.0\n", "");  // (the whole record)
  // At dt 0.002 s: the exact integrator's ledger integrates the dashpots' power by 3-point
  // Gauss panels, ceil(2 omega_max h) a step, and model 3's damper on the hinge's pounding
  // stiffness (omega_max 114 rad/s) leaves 1.5e-10 of the input at the example's dt 0.005 s
  // (docs/validation.md); the trajectory is exact at either.
  text = replace_once(text, "dt = 0.005", "dt = 0.002");
  const auto b = parse(text);
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact, ModelKind::kEquivalentDamper}) {
    const auto a = bp::run::analyze(b, kind, false);
    const auto p = bp::run::frames_response(a);
    EXPECT_LT(a.result.balance_error_rel, 1e-10) << bp::model::model_name(kind);
    double sum = 0.0;
    for (const auto& f : p.frames) sum += f.yield->plastic_work_J;
    for (const auto* s : {&p.left, &p.right}) sum += s->backfill_plastic_work_J.value_or(0.0);
    sum += p.hinges[0].restrainer->plastic_work_J;
    EXPECT_GT(a.result.energy.plastic_J, 0.0);
    EXPECT_NEAR(sum, a.result.energy.plastic_J, 1e-9 * a.result.energy.plastic_J) << bp::model::model_name(kind);
    EXPECT_GT(p.hinges[0].engagements, 0);
    BP_MEASURED("two-frame example, El Centro 1559 pts, %s: frame peaks %.4f / %.4f m, ductilities %.3f / %.3f, hinge "
                "%d %s, opening %.4f m, restrainer %.4g N; balance %.2e",
                bp::model::model_name(kind), p.frames[0].peak_abs_x_m, p.frames[1].peak_abs_x_m,
                p.frames[0].yield->ductility, p.frames[1].yield->ductility, p.hinges[0].engagements,
                kind == ModelKind::kClassicalImpact ? "impacts" : "closings", p.hinges[0].max_opening_m,
                p.hinges[0].restrainer->force_N, a.result.balance_error_rel);
  }
}

TEST(Frames, AHingeOpeningIsTrackedInsideSteps) {
  // The tracked extremes of x_1 - x_2 bound every history row's, and a fine history comes
  // within its step's reach of them.
  const auto b = parse(kTwoFrames);
  const auto a = bp::run::analyze(b, ModelKind::kGapSpring);
  const auto& h = a.result.history;
  double hi = -1e9, lo = 1e9;
  for (std::size_t row = 0; row < h.t_s.size(); ++row) {
    const double u = h.x_m[row * h.dof] - h.x_m[row * h.dof + 1];
    hi = std::max(hi, u), lo = std::min(lo, u);
  }
  EXPECT_GE(a.result.pair_max_m.at(0), hi);
  EXPECT_LE(a.result.pair_min_m.at(0), lo);
  EXPECT_NEAR(a.result.pair_max_m[0], hi, 1e-3 * (hi - lo));
  EXPECT_NEAR(a.result.pair_min_m[0], lo, 1e-3 * (hi - lo));
  EXPECT_GT(a.result.pair_max_m[0], b.hinges[0].gap_m);  // (the hinge closes)
}

TEST(Frames, AHingeMayChooseItsOwnTreatment) {
  const auto b = parse(replace_once(kTwoFrames, "restitution = 0.7", "restitution = 0.7\nmodel = 2"));
  const auto m = bp::model::build_model(b, ModelKind::kGapSpring);
  EXPECT_EQ(m.impacts.size(), 1u);  // the hinge's, between the frames
  EXPECT_EQ(m.gaps.size(), 2u);     // the abutments', as --model 1 says
  const auto a = bp::run::analyze(b, ModelKind::kGapSpring, false);
  const auto p = bp::run::frames_response(a);
  EXPECT_EQ(p.hinges[0].treatment, ModelKind::kClassicalImpact);
  EXPECT_GT(a.result.energy.impact_dissipated_J, 0.0);
  EXPECT_LT(a.result.balance_error_rel, 1e-10);
}

TEST(Frames, TheFileSaysWhatIsWrong) {
  auto has = [](const std::string& err, const std::string& what) {
    EXPECT_NE(err.find(what), std::string::npos) << err;
  };
  has(error_of(replace_once(kTwoFrames, "[[hinges]]\ngap = 0.05", "[deck]\nmass = 1\n[[hinges]]\ngap = 0.05")),
      "[[frames]] or [deck] and [pier], not both");
  has(error_of(replace_once(kTwoFrames, "[[hinges]]", "[[hinges]]\ngap = 0.01\n[[hinges]]")), "one [[hinges]] entry between each two frames");
  has(error_of(replace_once(kTwoFrames, "stiffness = 1.0e9\n", "")), "hinges[1].stiffness");
  EXPECT_EQ(error_of(replace_once(kTwoFrames, "stiffness = 1.0e9\n", ""), ModelKind::kClassicalImpact), "");
  has(error_of(replace_once(kTwoFrames, "restitution = 0.7\n", ""), ModelKind::kClassicalImpact), "hinges[1].restitution");
  has(error_of(replace_once(replace_once(kTwoFrames, "restitution = 0.7\n", ""), "restitution = 0.6", "equivalent_damping = 0"),
               ModelKind::kEquivalentDamper),
      "hinges[1].equivalent_damping");
  has(error_of(replace_once(kTwoFrames, "name = \"east\"", "name = \"west\"")), "frames[2].name");
  has(error_of(replace_once(kTwoFrames, "name = \"east\"", "name = \"east side\"")), "letters, digits");
  has(error_of(replace_once(kTwoFrames, "mass = 5.0e5", "mass = 5.0e5\ncolour = 1")), "frames[2].colour");
  has(error_of(replace_once(kTwoFrames, "stiffness = 9.0e7", "stiffness = 9.0e7\nyield_force = 1e6")), "frames[2].pier.yield_force");
  has(error_of(replace_once(kTwoFrames, "restitution = 0.7", "restitution = 0.7\nmodel = 4")), "hinges[1].model");
  has(error_of(replace_once(kTwoFrames, "restitution = 0.7", "restitution = 0.7\n[hinges.restrainer]\nstiffness = 1e7")),
      "hinges[1].restrainer.slack");
  has(error_of(std::string(kTwoFrames) + "[initial]\ndeck_velocity = 0.1\n"), "starts at rest");
  // Names that would make another element's: each element's name is its own.
  has(error_of(replace_once(kTwoFrames, "name = \"east\"", "name = \"abut_left\"")), "frames[2].name");
  has(error_of(replace_once(kTwoFrames, "name = \"east\"", "name = \"bearing_right\"")), "\"bearing_right\" is taken");
  has(error_of(replace_once(kTwoFrames, "[[hinges]]", "[[hinges]]\nname = \"west_pier\"")), "hinges[1].name");
  std::string seven = kTwoFrames;
  for (int i = 0; i < 5; ++i) seven = replace_once(seven, "[[hinges]]", "[[frames]]\nmass = 1e5\n[frames.pier]\nstiffness = 1e7\n[[hinges]]");
  has(error_of(seven), "at most 6 entries");
}

TEST(Frames, TheOutputsNameEachFrameAndElement) {
  const auto b = parse(replace_once(kTwoFrames, "restitution = 0.7", "restitution = 0.7\n[hinges.restrainer]\nstiffness = 2e7\nslack = 0.01"));
  const auto dir = std::filesystem::temp_directory_path() / "bridgepound_frames_outputs";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto a = bp::run::analyze(b, ModelKind::kClassicalImpact);
  bp::io::write_run_outputs(a, dir);
  const std::string history = slurp(dir / "history.csv"), events = slurp(dir / "events.csv");
  EXPECT_EQ(history.substr(0, history.find('\n')),
            "t_s,abut_left_x_m,abut_left_v_m_s,west_x_m,west_v_m_s,east_x_m,east_v_m_s,abut_right_x_m,abut_right_v_m_s,"
            "input_J,kinetic_J,strain_J,damping_J,impact_dissipated_J,frames_impact_loss_J,equivalent_damper_J,"
            "balance_residual_J");
  EXPECT_EQ(events.substr(0, events.find('\n')),
            "t_s,element,kind,closing_speed_m_s,left_v_before_m_s,right_v_before_m_s,left_v_after_m_s,"
            "right_v_after_m_s,dissipated_J,frames_loss_J");
  EXPECT_NE(events.find(",hinge_1,impact,"), std::string::npos);
  EXPECT_NE(events.find(",hinge_1_restrainer,taut,"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(j["frames"][1]["name"], "east");
  EXPECT_EQ(j["hinges"][0]["model"], "classical-impact");
  EXPECT_GT(j["hinges"][0]["impacts"].get<int>(), 0);
  EXPECT_TRUE(j["hinges"][0].contains("restrainer"));
  EXPECT_TRUE(j["bridge"].contains("frames[2].pier.stiffness"));
  EXPECT_FALSE(j.contains("deck"));
  std::filesystem::remove_all(dir);
}

TEST(Frames, TheExportWritesEachElementWithItsOpenSeesCounterpart) {
  // examples/two-frame-bridge.toml, model 1: Steel01 bents, the SDC 2.0 fills as ElasticPPGap
  // in compression with damage, the hinge as ElasticPPGap in compression (gap -1.5 in) between
  // the frames' nodes, the restrainer as ElasticPPGap in tension (gap +0.5 in, F_y > 0, damage).
  const auto b = bp::io::load_bridge_file(std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-frame-bridge.toml");
  bp::opensees::Options o;
  o.generator = "test";
  const std::string tcl = bp::opensees::script(b, ModelKind::kGapSpring, bp::run::read_record(b), o);
  auto has = [&](const std::string& line) { EXPECT_NE(tcl.find(line), std::string::npos) << line; };
  has("uniaxialMaterial Steel01 1 4270292.75065008 87563417.62323818 0.03\n");
  has("uniaxialMaterial ElasticPPGap 5 371268890.7225299 -5669863.068596554 -0.0254 0.0 damage\n");
  has("uniaxialMaterial ElasticPPGap 7 4378170881.161909 -1e+20 -0.038099999999999995 0.0\n");
  has("uniaxialMaterial ElasticPPGap 8 19439078.712358877 1040883.857970957 0.0127 0.0 damage\n");
  has("element zeroLength 5 1 2 -mat 7 -dir 1\n");  // frame_1 (iNode) to frame_2: x_2 - x_1
  has("element zeroLength 6 1 2 -mat 8 -dir 1\n");
  has("recorder Node -file frames_disp.out -time -node 1 2 -dof 1 disp");
  // Model 2: the hinge's impact as a stiff ViscoelasticGap between the frames (nodes 2, 3).
  const std::string two = bp::opensees::script(b, ModelKind::kClassicalImpact, bp::run::read_record(b), o);
  EXPECT_NE(two.find("(APPROXIMATE)"), std::string::npos);
  EXPECT_NE(two.find("ViscoelasticGap"), std::string::npos);
  EXPECT_NE(two.find("element zeroLength"), std::string::npos);
  // Model 3 with the yielding fills: ViscoelasticGap does not yield.
  EXPECT_THROW(bp::opensees::script(b, ModelKind::kEquivalentDamper, bp::run::read_record(b), o), bp::InputError);
  // A fill that recovers its set: ElasticPPGap without damage, models 1 and 2 (one deck too).
  const auto r = bp::io::load_bridge_file(std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-frame-bridge.toml",
                                          {{"abutments.right.backfill_set=recovered", "--set"}});
  const std::string rec = bp::opensees::script(r, ModelKind::kGapSpring, bp::run::read_record(r), o);
  EXPECT_NE(rec.find("uniaxialMaterial ElasticPPGap 5 371268890.7225299 -5669863.068596554 -0.0254 0.0\n"),
            std::string::npos);  // (the right one)
  EXPECT_NE(rec.find("uniaxialMaterial ElasticPPGap 6 371268890.7225299 -5669863.068596554 -0.0254 0.0 damage\n"),
            std::string::npos);
  const auto one = bp::io::load_bridge_file(std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/yielding-overcrossing.toml",
                                            {{"abutments.backfill_set=recovered", "--set"}});
  for (auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact}) {
    const std::string t = bp::opensees::script(one, kind, bp::run::read_record(one), o);
    EXPECT_NE(t.find("ElasticPPGap"), std::string::npos);
    EXPECT_EQ(t.find(" damage\n"), std::string::npos);
  }
}

TEST(Frames, TheCalibrationFindsOneRatioForEveryGap) {
  // The energy criterion over every gap: every damper's energy L3 against every frame's
  // impact loss L2, one ratio zeta for all, each gap's c = zeta 2 sqrt(k m) of its own; the
  // bridge file given that ratio at every gap is the calibrated model 3.
  const auto b = bp::io::load_bridge_file(std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-frame-bridge.toml");
  const auto c = bp::calibrate::calibrate(b, bp::run::read_record(b), {});
  ASSERT_TRUE(c.reached);
  EXPECT_GT(c.target_deck_loss_J, 0.0);
  EXPECT_NEAR(c.achieved_deck_loss_J, c.target_deck_loss_J, 1e-8 * c.target_deck_loss_J);
  const double zeta = c.zeta_deck_on_abutment;
  EXPECT_NEAR(c.c_eq_N_s_per_m, zeta * bp::calibrate::damping_unit(b), 1e-9 * c.c_eq_N_s_per_m);
  auto given = b;
  for (auto* a : {&given.left, &given.right}) a->equivalent_damping_ratio = zeta;
  given.hinges[0].equivalent_damping_ratio = zeta;
  const auto a = bp::run::analyze(given, ModelKind::kEquivalentDamper, false);
  EXPECT_NEAR(a.result.energy.equivalent_damper_J, c.target_deck_loss_J, 1e-8 * c.target_deck_loss_J);
  const double m1 = b.frames[0].mass_kg, m2 = b.frames[1].mass_kg;
  for (const auto& g : a.model.gaps)
    if (a.model.labels[static_cast<std::size_t>(g.label)] == "hinge") {
      EXPECT_NEAR(g.damping_N_s_per_m, zeta * 2 * std::sqrt(g.stiffness_N_per_m * m1 * m2 / (m1 + m2)), 1e-6 * g.damping_N_s_per_m);
    }
  BP_MEASURED("two-frame example, synthetic x 1.5: one ratio %.4f for every gap, L2 = L3 = %.6g J, %d model-3 runs",
              zeta, c.target_deck_loss_J, c.model3_runs);
}

}  // namespace
