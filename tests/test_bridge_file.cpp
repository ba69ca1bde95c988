// Bridge files (interface.md, "Bridge file"): every rejected input names the file, the line
// of the value, the key and the value; accepted inputs give the SI values of the BridgeSpec.

#include "bridgepound/io/bridge_file.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "support.hpp"

namespace {

namespace io = bridgepound::io;
namespace fs = std::filesystem;
using bridgepound::InputError;
using bridgepound::InputErrorInfo;

// Reference values written out here, independently of the units module.
constexpr double kKip_N = 4448.2216152605;
constexpr double kInch_m = 0.0254;

const std::string kName = "bad.toml";

/// A complete, valid bridge file. Every test starts from it and changes one thing.
const std::string kBase = R"(title = "Test bridge"

[deck]
mass = 800000.0

[pier]
stiffness = 49300000.0
damping_ratio = 0.05

[abutments]
gap = 0.025
stiffness = 150000000.0
mass = 200000.0
restitution = 0.6

[motion]
source = "builtin:synthetic"
scale = 1.0
duration = 10.0

[analysis]
integrator = "wilson-theta"
theta = 1.4
dt = 0.005
)";


/// `text` with `line` inserted after the line that is exactly `header` ("" = at the top).
std::string insert_after(std::string text, const std::string& header, const std::string& line) {
  if (header.empty()) return line + "\n" + text;
  const auto pos = text.find("\n" + header + "\n");
  if (pos == std::string::npos) {
    ADD_FAILURE() << "'" << header << "' is not a line of the document";
    return text;
  }
  text.insert(pos + header.size() + 2, line + "\n");
  return text;
}

/// 1-based number of the line that starts with `needle` (0 if none).
long line_of(const std::string& text, const std::string& needle) {
  long line = 1;
  std::size_t start = 0;
  while (start <= text.size()) {
    if (text.compare(start, needle.size(), needle) == 0) return line;
    const auto nl = text.find('\n', start);
    if (nl == std::string::npos) break;
    start = nl + 1;
    ++line;
  }
  ADD_FAILURE() << "no line starts with '" << needle << "'";
  return 0;
}

struct Rejection {
  InputErrorInfo info;
  std::string what;
  bool thrown = false;
};

Rejection reject(const std::string& text, const std::vector<io::Override>& overrides = {}) {
  Rejection r;
  try {
    (void)io::parse_bridge(text, kName, overrides);
  } catch (const InputError& e) {
    r.info = e.info();
    r.what = e.what();
    r.thrown = true;
  }
  return r;
}

/// Asserts that `text` is rejected with an error at FILE:LINE naming KEY and VALUE, and
/// that what() says all four. Returns the rejection for further checks.
Rejection expect_rejected(const std::string& text, const std::string& file, long line,
                          const std::string& key, const std::string& value,
                          const std::vector<io::Override>& overrides = {}) {
  const Rejection r = reject(text, overrides);
  EXPECT_TRUE(r.thrown) << "accepted:\n" << text;
  if (!r.thrown) return r;
  EXPECT_EQ(r.info.file, file) << r.what;
  EXPECT_EQ(r.info.line, line) << r.what;
  EXPECT_EQ(r.info.key, key) << r.what;
  EXPECT_EQ(r.info.value, value) << r.what;
  EXPECT_FALSE(r.info.expected.empty()) << r.what;
  const std::string where = line > 0 ? file + ":" + std::to_string(line) : file;
  EXPECT_NE(r.what.find(where), std::string::npos) << r.what;
  EXPECT_NE(r.what.find("'" + key + "'"), std::string::npos) << r.what;
  if (!value.empty()) {
    EXPECT_NE(r.what.find("'" + value + "'"), std::string::npos) << r.what;
  }
  return r;
}

/// The document with `line` put into the table `header` is rejected at that line, naming
/// `key` and `value`.
Rejection expect_line_rejected(const std::string& text, const std::string& key,
                               const std::string& value, const std::string& line_start) {
  return expect_rejected(text, kName, line_of(text, line_start), key, value);
}

/// `line` (e.g. "mass = -1") replacing `from` in the base document is rejected there.
Rejection expect_replacement_rejected(const std::string& from, const std::string& line,
                                      const std::string& key, const std::string& value) {
  SCOPED_TRACE(line);
  const std::string text = bptest::replace_once(kBase, from, line);
  return expect_line_rejected(text, key, value, line);
}

/// `line` inserted into table `header` of the base document is rejected there.
Rejection expect_insertion_rejected(const std::string& header, const std::string& line,
                                    const std::string& key, const std::string& value) {
  SCOPED_TRACE(header + " / " + line);
  const std::string text = insert_after(kBase, header, line);
  return expect_line_rejected(text, key, value, line);
}

/// A missing value: no line and no value, but the file and the key.
Rejection expect_missing(const std::string& text, const std::string& key) {
  const Rejection r = reject(text);
  EXPECT_TRUE(r.thrown) << "accepted:\n" << text;
  if (!r.thrown) return r;
  EXPECT_EQ(r.info.file, kName) << r.what;
  EXPECT_EQ(r.info.key, key) << r.what;
  EXPECT_NE(r.what.find(kName), std::string::npos) << r.what;
  EXPECT_NE(r.what.find("'" + key + "'"), std::string::npos) << r.what;
  EXPECT_NE(r.what.find("missing"), std::string::npos) << r.what;
  return r;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// ---------------------------------------------------------------------------------------
// The base document itself

TEST(BridgeFile, BaseDocumentGivesItsValuesInSi) {
  const auto b = io::parse_bridge(kBase, "bridge.toml");
  EXPECT_EQ(b.file, "bridge.toml");
  EXPECT_EQ(b.title, "Test bridge");
  EXPECT_EQ(b.deck_mass_kg, 8.0e5);
  EXPECT_EQ(b.pier_stiffness_N_per_m, 4.93e7);
  ASSERT_TRUE(b.pier_damping_ratio.has_value());
  EXPECT_EQ(*b.pier_damping_ratio, 0.05);
  EXPECT_FALSE(b.pier_damping_N_s_per_m.has_value());
  EXPECT_DOUBLE_EQ(b.pier_damping(), 2.0 * 0.05 * std::sqrt(4.93e7 * 8.0e5));
  for (const auto* a : {&b.left, &b.right}) {
    EXPECT_EQ(a->gap_m, 0.025);
    EXPECT_EQ(a->stiffness_N_per_m, 1.5e8);
    EXPECT_EQ(a->tension_stiffness_N_per_m, 1.5e8);
    ASSERT_TRUE(a->mass_kg.has_value());
    EXPECT_EQ(*a->mass_kg, 2.0e5);
    ASSERT_TRUE(a->restitution.has_value());
    EXPECT_EQ(*a->restitution, 0.6);
    EXPECT_EQ(a->damping_N_s_per_m, 0.0);
  }
  EXPECT_EQ(b.motion.source, "builtin:synthetic");
  EXPECT_EQ(b.motion_scale, 1.0);
  EXPECT_EQ(b.motion_duration_s, 10.0);
  EXPECT_EQ(b.analysis.integrator, bridgepound::model::IntegratorKind::kWilsonTheta);
  EXPECT_EQ(b.analysis.theta, 1.4);
  EXPECT_EQ(b.analysis.dt_s, 0.005);
  EXPECT_EQ(b.analysis.output_stride, 1);
}

TEST(BridgeFile, OptionalTablesDefault) {
  const std::string text = R"(
[deck]
mass = 1000
[pier]
stiffness = 2000
[abutments]
gap = 0.01
stiffness = 3000
)";
  const auto b = io::parse_bridge(text, "min.toml");
  EXPECT_EQ(b.deck_mass_kg, 1000.0);
  EXPECT_EQ(b.pier_stiffness_N_per_m, 2000.0);
  EXPECT_EQ(b.pier_damping(), 0.0);
  EXPECT_EQ(b.left.gap_m, 0.01);
  EXPECT_EQ(b.right.stiffness_N_per_m, 3000.0);
  EXPECT_FALSE(b.left.mass_kg.has_value());
  EXPECT_FALSE(b.right.restitution.has_value());
  EXPECT_EQ(b.motion.source, "builtin:synthetic");
  EXPECT_EQ(b.motion_duration_s, 0.0);
  EXPECT_EQ(b.analysis.dt_s, 0.0);
  EXPECT_EQ(b.initial_deck_displacement_m, 0.0);
  EXPECT_EQ(b.initial_deck_velocity_m_s, 0.0);
}

TEST(BridgeFile, TheExampleFileLoads) {
  const std::string path = std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-span-overcrossing.toml";
  const auto b = io::load_bridge_file(path);
  EXPECT_EQ(b.file, path);
  EXPECT_GT(b.deck_mass_kg, 0.0);
  EXPECT_GT(b.left.gap_m, 0.0);
  EXPECT_EQ(b.left.tension_stiffness_N_per_m, b.left.stiffness_N_per_m);
  EXPECT_EQ(b.motion.source, "builtin:synthetic");
}

// ---------------------------------------------------------------------------------------
// Sides, defaults and paths

TEST(BridgeFile, SideTableOverridesOneSideOnly) {
  std::string text = kBase + R"(
[abutments.left]
gap = 0.05
stiffness = 2.0e8
mass = 1.0e5
)";
  const auto b = io::parse_bridge(text, kName);
  EXPECT_EQ(b.left.gap_m, 0.05);
  EXPECT_EQ(b.left.stiffness_N_per_m, 2.0e8);
  EXPECT_EQ(*b.left.mass_kg, 1.0e5);
  EXPECT_EQ(*b.left.restitution, 0.6);  // not overridden: the common value
  EXPECT_EQ(b.right.gap_m, 0.025);
  EXPECT_EQ(b.right.stiffness_N_per_m, 1.5e8);
  EXPECT_EQ(*b.right.mass_kg, 2.0e5);
}

TEST(BridgeFile, RightSideTableOverridesRightOnly) {
  std::string text = kBase + "\n[abutments.right]\nrestitution = 0.2\ngap = \"30 mm\"\n";
  const auto b = io::parse_bridge(text, kName);
  EXPECT_EQ(*b.right.restitution, 0.2);
  EXPECT_DOUBLE_EQ(b.right.gap_m, 0.030);
  EXPECT_EQ(*b.left.restitution, 0.6);
  EXPECT_EQ(b.left.gap_m, 0.025);
}

TEST(BridgeFile, TensionStiffnessDefaultsToEachSidesStiffness) {
  std::string text = kBase + "\n[abutments.left]\nstiffness = 7.0e7\n";
  const auto b = io::parse_bridge(text, kName);
  EXPECT_EQ(b.left.tension_stiffness_N_per_m, 7.0e7);
  EXPECT_EQ(b.right.tension_stiffness_N_per_m, 1.5e8);
}

TEST(BridgeFile, TensionStiffnessGivenIsKept) {
  std::string text = insert_after(kBase, "[abutments]", "tension_stiffness = 3.0e7");
  text += "\n[abutments.right]\ntension_stiffness = 1.0e7\n";
  const auto b = io::parse_bridge(text, kName);
  EXPECT_EQ(b.left.tension_stiffness_N_per_m, 3.0e7);
  EXPECT_EQ(b.right.tension_stiffness_N_per_m, 1.0e7);
  EXPECT_EQ(b.left.stiffness_N_per_m, 1.5e8);
}

TEST(BridgeFile, RequiredAbutmentValuesMayComeFromBothSideTables) {
  const std::string text = R"(
[deck]
mass = 1000
[pier]
stiffness = 2000
[abutments.left]
gap = 0.01
stiffness = 3000
[abutments.right]
gap = 0.02
stiffness = 4000
)";
  const auto b = io::parse_bridge(text, kName);
  EXPECT_EQ(b.left.gap_m, 0.01);
  EXPECT_EQ(b.right.gap_m, 0.02);
  EXPECT_EQ(b.left.tension_stiffness_N_per_m, 3000.0);
  EXPECT_EQ(b.right.tension_stiffness_N_per_m, 4000.0);
}

TEST(BridgeFile, EquivalentDampingOnOneSideGivenTheOtherWay) {
  std::string text = insert_after(kBase, "[abutments]", "equivalent_damping = 2.0e6");
  text += "\n[abutments.left]\nequivalent_damping_ratio = 0.1\n";
  const auto b = io::parse_bridge(text, kName);
  ASSERT_TRUE(b.left.equivalent_damping_ratio.has_value());
  EXPECT_EQ(*b.left.equivalent_damping_ratio, 0.1);
  EXPECT_FALSE(b.left.equivalent_damping_N_s_per_m.has_value());
  EXPECT_FALSE(b.right.equivalent_damping_ratio.has_value());
  EXPECT_EQ(b.right.equivalent_damping_N_s_per_m, 2.0e6);
}

TEST(BridgeFile, PierDampingCoefficientInsteadOfRatio) {
  const std::string text = bptest::replace_once(kBase, "damping_ratio = 0.05", "damping = \"120 kN*s/m\"");
  const auto b = io::parse_bridge(text, kName);
  ASSERT_TRUE(b.pier_damping_N_s_per_m.has_value());
  EXPECT_DOUBLE_EQ(*b.pier_damping_N_s_per_m, 120.0e3);
  EXPECT_FALSE(b.pier_damping_ratio.has_value());
  EXPECT_DOUBLE_EQ(b.pier_damping(), 120.0e3);
}

TEST(BridgeFile, RelativeMotionSourceIsTakenFromBaseDir) {
  const std::string text = bptest::replace_once(kBase, "source = \"builtin:synthetic\"", "source = \"records/elc.at2\"");
  const auto b = io::parse_bridge(text, kName, {}, "/data/bridges");
  EXPECT_EQ(fs::path(b.motion.source), fs::path("/data/bridges/records/elc.at2"));
  const auto up = io::parse_bridge(bptest::replace_once(kBase, "source = \"builtin:synthetic\"", "source = \"../elc.at2\""),
                                   kName, {}, "/data/bridges");
  EXPECT_EQ(fs::path(up.motion.source), fs::path("/data/elc.at2"));
}

TEST(BridgeFile, AbsoluteAndBuiltinMotionSourcesAreKept) {
  const auto a = io::parse_bridge(bptest::replace_once(kBase, "source = \"builtin:synthetic\"", "source = \"/records/x.at2\""),
                                  kName, {}, "/data/bridges");
  EXPECT_EQ(a.motion.source, "/records/x.at2");
  const auto q = io::parse_bridge(bptest::replace_once(kBase, "source = \"builtin:synthetic\"",
                                          "source = \"builtin:quiet?duration=2&dt=0.01\""),
                                  kName, {}, "/data/bridges");
  EXPECT_EQ(q.motion.source, "builtin:quiet?duration=2&dt=0.01");
}

TEST(BridgeFile, LoadBridgeFileResolvesMotionAgainstTheFilesFolder) {
  fs::path dir;
  for (int i = 0;; ++i) {
    dir = fs::path("/tmp") / ("bridgepound-bridgefile-" + std::to_string(::getpid()) + "-" + std::to_string(i));
    if (fs::create_directory(dir)) break;
  }
  const fs::path file = dir / "b.toml";
  {
    std::FILE* f = std::fopen(file.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    const std::string text = bptest::replace_once(kBase, "source = \"builtin:synthetic\"", "source = \"rec.at2\"");
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  const auto b = io::load_bridge_file(file.string());
  EXPECT_EQ(fs::path(b.motion.source), dir / "rec.at2");
  fs::remove_all(dir);
}

TEST(BridgeFile, InitialStateWithSideTables) {
  const std::string text = kBase + R"(
[initial]
deck_displacement = "10 mm"
deck_velocity = 0.5
abutment_velocity = 0.1
[initial.right]
abutment_velocity = -0.2
)";
  const auto b = io::parse_bridge(text, kName);
  EXPECT_DOUBLE_EQ(b.initial_deck_displacement_m, 0.010);
  EXPECT_EQ(b.initial_deck_velocity_m_s, 0.5);
  EXPECT_EQ(b.left.initial_velocity_m_s, 0.1);
  EXPECT_EQ(b.right.initial_velocity_m_s, -0.2);
}

TEST(BridgeFile, BoundaryValuesAreAccepted) {
  std::string text = bptest::replace_once(kBase, "restitution = 0.6", "restitution = 0");
  text = bptest::replace_once(text, "theta = 1.4", "theta = 1.37");
  text = bptest::replace_once(text, "gap = 0.025", "gap = 0");
  text = bptest::replace_once(text, "stiffness = 49300000.0", "stiffness = 0");
  text = insert_after(text, "[analysis]", "output_stride = 1");
  text += "\n[abutments.left]\nrestitution = 1\n";
  const auto b = io::parse_bridge(text, kName);
  EXPECT_EQ(*b.right.restitution, 0.0);
  EXPECT_EQ(*b.left.restitution, 1.0);
  EXPECT_EQ(b.analysis.theta, 1.37);
  EXPECT_EQ(b.left.gap_m, 0.0);
  EXPECT_EQ(b.pier_stiffness_N_per_m, 0.0);
  EXPECT_EQ(b.analysis.output_stride, 1);
}

// ---------------------------------------------------------------------------------------
// Numbers with units

TEST(BridgeFile, NumbersWithUnitsAreConvertedToSiExactly) {
  std::string text = bptest::replace_once(kBase, "stiffness = 49300000.0", "stiffness = \"850 kip/in\"");
  text = bptest::replace_once(text, "mass = 800000.0", "mass = \"800 t\"");
  text = bptest::replace_once(text, "gap = 0.025", "gap = \"1 in\"");
  text = bptest::replace_once(text, "stiffness = 150000000.0", "stiffness = \"1.5e5 kN/m\"");
  text = bptest::replace_once(text, "mass = 200000.0", "mass = \"200000 kg\"");
  text = bptest::replace_once(text, "dt = 0.005", "dt = \"5 ms\"");
  text = bptest::replace_once(text, "duration = 10.0", "duration = \"10 s\"");
  text += "\n[abutments.right]\ngap = \"25 mm\"\ndamping = \"120 kN*s/m\"\n";
  const auto b = io::parse_bridge(text, kName);
  EXPECT_EQ(b.pier_stiffness_N_per_m, 850.0 * kKip_N / kInch_m);
  EXPECT_DOUBLE_EQ(b.deck_mass_kg, 800.0 * 1000.0);
  EXPECT_DOUBLE_EQ(b.left.gap_m, 1.0 * kInch_m);
  EXPECT_DOUBLE_EQ(b.right.gap_m, 25.0 / 1000.0);
  EXPECT_DOUBLE_EQ(b.left.stiffness_N_per_m, 1.5e5 * 1000.0);
  EXPECT_EQ(*b.left.mass_kg, 200000.0);
  EXPECT_DOUBLE_EQ(b.right.damping_N_s_per_m, 120.0 * 1000.0);
  EXPECT_EQ(b.left.damping_N_s_per_m, 0.0);
  EXPECT_DOUBLE_EQ(b.analysis.dt_s, 5.0 / 1000.0);
  EXPECT_DOUBLE_EQ(b.motion_duration_s, 10.0);
  // tension_stiffness defaults to the converted stiffness.
  EXPECT_DOUBLE_EQ(b.left.tension_stiffness_N_per_m, 1.5e5 * 1000.0);
}

TEST(BridgeFile, RejectsUnknownUnit) {
  const auto r = expect_replacement_rejected("gap = 0.025", "gap = \"3 furlongs\"", "abutments.gap", "3 furlongs");
  EXPECT_TRUE(contains(r.what, "furlongs")) << r.what;
}

TEST(BridgeFile, RejectsDimensionallyWrongUnit) {
  const auto r = expect_replacement_rejected("gap = 0.025", "gap = \"25 kg\"", "abutments.gap", "25 kg");
  EXPECT_TRUE(contains(r.what, "length")) << r.what;
  expect_replacement_rejected("stiffness = 49300000.0", "stiffness = \"850 kip\"", "pier.stiffness", "850 kip");
  expect_replacement_rejected("dt = 0.005", "dt = \"5 mm\"", "analysis.dt", "5 mm");
  expect_replacement_rejected("mass = 800000.0", "mass = \"800 kN/m\"", "deck.mass", "800 kN/m");
}

TEST(BridgeFile, RejectsUnitThatIsNotANumber) {
  expect_replacement_rejected("mass = 800000.0", "mass = \"heavy\"", "deck.mass", "heavy");
  expect_replacement_rejected("mass = 800000.0", "mass = \"\"", "deck.mass", "");
}

// ---------------------------------------------------------------------------------------
// Unknown keys

TEST(BridgeFile, RejectsUnknownTopLevelKey) {
  const auto r = expect_insertion_rejected("", "colour = \"red\"", "colour", "red");
  EXPECT_TRUE(contains(r.info.expected, "top level")) << r.what;
  EXPECT_FALSE(contains(r.info.expected, "[]")) << r.what;
  EXPECT_TRUE(contains(r.info.expected, "abutments")) << "lists the keys allowed: " << r.what;
}

TEST(BridgeFile, RejectsUnknownTopLevelTable) {
  const std::string text = kBase + "\n[extras]\nx = 1\n";
  expect_line_rejected(text, "extras", "(a table)", "[extras]");
}

TEST(BridgeFile, RejectsUnknownKeyInEachTable) {
  expect_insertion_rejected("[deck]", "weight = 5", "deck.weight", "5");
  expect_insertion_rejected("[pier]", "damping_ration = 0.05", "pier.damping_ration", "0.05");
  expect_insertion_rejected("[abutments]", "gapp = 3", "abutments.gapp", "3");
  expect_insertion_rejected("[motion]", "sorce = \"x.at2\"", "motion.sorce", "x.at2");
  expect_insertion_rejected("[analysis]", "method = \"newmark\"", "analysis.method", "newmark");
  // A key of another table is unknown here.
  expect_insertion_rejected("[deck]", "stiffness = 4", "deck.stiffness", "4");
}

TEST(BridgeFile, RejectsUnknownKeyInSideTables) {
  for (const std::string side : {"left", "right"}) {
    SCOPED_TRACE(side);
    const std::string text = kBase + "\n[abutments." + side + "]\ngap = 0.03\nstifness = 7\n";
    expect_line_rejected(text, "abutments." + side + ".stifness", "7", "stifness = 7");
  }
  // Keys of [abutments] that are not per-side keys.
  const std::string text = kBase + "\n[abutments.left]\nleft = 1\n";
  expect_line_rejected(text, "abutments.left.left", "1", "left = 1");
}

TEST(BridgeFile, RejectsUnknownSideTable) {
  const std::string text = kBase + "\n[abutments.middle]\ngap = 0.03\n";
  expect_line_rejected(text, "abutments.middle", "(a table)", "[abutments.middle]");
}

TEST(BridgeFile, RejectsUnknownKeyInInitial) {
  const std::string text = kBase + "\n[initial]\ndeck_speed = 2\n";
  expect_line_rejected(text, "initial.deck_speed", "2", "deck_speed = 2");
  const std::string side = kBase + "\n[initial.left]\ndeck_velocity = 2\n";
  expect_line_rejected(side, "initial.left.deck_velocity", "2", "deck_velocity = 2");
}

TEST(BridgeFile, RejectedValueIsQuotedAsWritten) {
  expect_replacement_rejected("mass = 800000.0", "mass = -8.0e5  # a comment", "deck.mass", "-8.0e5");
  expect_replacement_rejected("theta = 1.4", "theta = 1.300", "analysis.theta", "1.300");
  expect_replacement_rejected("stiffness = 49300000.0", "stiffness = -4_930", "pier.stiffness", "-4_930");
  // Columns count characters, not bytes: a key with accents before the value.
  expect_line_rejected(kBase + "\n[abutments.left]\n\"cl\u00e9\" = 1e-3\n", "abutments.left.cl\u00e9", "1e-3",
                       "\"cl\u00e9\"");
  expect_rejected(kBase, "--set deck.mass=-2.50e5", 0, "deck.mass", "-2.50e5",
                  io::set_overrides({"deck.mass=-2.50e5"}));
}

// ---------------------------------------------------------------------------------------
// Wrong types

TEST(BridgeFile, RejectsStringWhereNumber) {
  expect_replacement_rejected("restitution = 0.6", "restitution = \"high\"", "abutments.restitution", "high");
  expect_replacement_rejected("theta = 1.4", "theta = \"wide\"", "analysis.theta", "wide");
}

TEST(BridgeFile, RejectsBooleanWhereNumber) {
  expect_replacement_rejected("mass = 800000.0", "mass = true", "deck.mass", "true");
}

TEST(BridgeFile, RejectsTableWhereValue) {
  expect_replacement_rejected("stiffness = 49300000.0", "stiffness = { value = 4 }", "pier.stiffness",
                              "(a table)");
  const std::string text = bptest::replace_once(kBase, "mass = 800000.0", "") + "\n[deck.mass]\nvalue = 1\n";
  expect_line_rejected(text, "deck.mass", "(a table)", "[deck.mass]");
}

TEST(BridgeFile, RejectsArrayWhereValue) {
  expect_replacement_rejected("gap = 0.025", "gap = [1, 2]", "abutments.gap", "(an array)");
}

TEST(BridgeFile, RejectsValueWhereTable) {
  const std::string text = bptest::replace_once(kBase, "[deck]\nmass = 800000.0\n", "");
  const std::string with_value = insert_after(text, "", "deck = 5");
  expect_line_rejected(with_value, "deck", "5", "deck = 5");
  expect_line_rejected(insert_after(kBase, "[abutments]", "left = 3"), "abutments.left", "3", "left = 3");
}

TEST(BridgeFile, RejectsNumberWhereString) {
  expect_replacement_rejected("title = \"Test bridge\"", "title = 5", "title", "5");
  expect_replacement_rejected("source = \"builtin:synthetic\"", "source = 3", "motion.source", "3");
  expect_replacement_rejected("integrator = \"wilson-theta\"", "integrator = 1", "analysis.integrator", "1");
}

TEST(BridgeFile, RejectsFractionalOutputStride) {
  expect_insertion_rejected("[analysis]", "output_stride = 2.5", "analysis.output_stride", "2.5");
}

TEST(BridgeFile, RejectsUnknownChoices) {
  expect_replacement_rejected("integrator = \"wilson-theta\"", "integrator = \"leapfrog\"",
                              "analysis.integrator", "leapfrog");
  expect_insertion_rejected("[motion]", "format = \"csv\"", "motion.format", "csv");
  expect_insertion_rejected("[motion]", "units = \"km/h/s\"", "motion.units", "km/h/s");
  expect_insertion_rejected("[abutments]", "equivalent_damper = \"sticky\"", "abutments.equivalent_damper",
                            "sticky");
}

// ---------------------------------------------------------------------------------------
// Missing required values

TEST(BridgeFile, RejectsMissingDeckMass) {
  expect_missing(bptest::replace_once(kBase, "mass = 800000.0\n", ""), "deck.mass");
  expect_missing(bptest::replace_once(kBase, "[deck]\nmass = 800000.0\n", ""), "deck.mass");
}

TEST(BridgeFile, RejectsMissingPierStiffness) {
  expect_missing(bptest::replace_once(kBase, "stiffness = 49300000.0\n", ""), "pier.stiffness");
  expect_missing(bptest::replace_once(kBase, "[pier]\nstiffness = 49300000.0\ndamping_ratio = 0.05\n", ""), "pier.stiffness");
}

TEST(BridgeFile, RejectsMissingAbutmentGapAndStiffness) {
  for (const std::string key : {"gap", "stiffness"}) {
    SCOPED_TRACE(key);
    const std::string line = key == "gap" ? "gap = 0.025\n" : "stiffness = 150000000.0\n";
    const std::string text = bptest::replace_once(kBase, line, "");
    const Rejection r = reject(text);
    ASSERT_TRUE(r.thrown);
    EXPECT_EQ(r.info.file, kName);
    // Neither side has it: the message says the common key to give.
    EXPECT_TRUE(r.info.key == "abutments." + key || r.info.key == "abutments.left." + key ||
                r.info.key == "abutments.right." + key)
        << r.what;
    EXPECT_TRUE(contains(r.what, "abutments." + key)) << r.what;
    EXPECT_TRUE(contains(r.what, kName)) << r.what;
    EXPECT_TRUE(contains(r.what, "missing")) << r.what;
  }
  expect_missing(bptest::replace_once(kBase, "[abutments]\ngap = 0.025\nstiffness = 150000000.0\nmass = 200000.0\nrestitution = 0.6\n", ""),
                 "abutments.gap");
}

TEST(BridgeFile, RejectsAbutmentValueGivenForOneSideOnly) {
  {
    const std::string text = bptest::replace_once(kBase, "gap = 0.025\n", "") + "\n[abutments.left]\ngap = 0.03\n";
    expect_missing(text, "abutments.right.gap");
  }
  {
    const std::string text = bptest::replace_once(kBase, "gap = 0.025\n", "") + "\n[abutments.right]\ngap = 0.03\n";
    expect_missing(text, "abutments.left.gap");
  }
  {
    const std::string text =
        bptest::replace_once(kBase, "stiffness = 150000000.0\n", "") + "\n[abutments.right]\nstiffness = 1e8\n";
    expect_missing(text, "abutments.left.stiffness");
  }
  {
    const std::string text =
        bptest::replace_once(kBase, "stiffness = 150000000.0\n", "") + "\n[abutments.left]\nstiffness = 1e8\n";
    expect_missing(text, "abutments.right.stiffness");
  }
}

// ---------------------------------------------------------------------------------------
// Impossible values

TEST(BridgeFile, RejectsNonPositiveMass) {
  expect_replacement_rejected("mass = 800000.0", "mass = 0", "deck.mass", "0");
  expect_replacement_rejected("mass = 800000.0", "mass = -1", "deck.mass", "-1");
  expect_replacement_rejected("mass = 800000.0", "mass = \"-5 t\"", "deck.mass", "-5 t");
  expect_replacement_rejected("mass = 200000.0", "mass = 0", "abutments.mass", "0");
  expect_line_rejected(kBase + "\n[abutments.right]\nmass = -3\n", "abutments.right.mass", "-3", "mass = -3");
}

TEST(BridgeFile, RejectsNonFiniteNumbers) {
  expect_replacement_rejected("mass = 800000.0", "mass = nan", "deck.mass", "nan");
  expect_replacement_rejected("stiffness = 49300000.0", "stiffness = inf", "pier.stiffness", "inf");
}

TEST(BridgeFile, RejectsNegativeStiffness) {
  expect_replacement_rejected("stiffness = 49300000.0", "stiffness = -1", "pier.stiffness", "-1");
  expect_replacement_rejected("stiffness = 150000000.0", "stiffness = -2", "abutments.stiffness", "-2");
  expect_insertion_rejected("[abutments]", "tension_stiffness = -3", "abutments.tension_stiffness", "-3");
  expect_line_rejected(kBase + "\n[abutments.left]\nstiffness = -4\n", "abutments.left.stiffness", "-4",
                       "stiffness = -4");
}

TEST(BridgeFile, RejectsNegativeGap) {
  expect_replacement_rejected("gap = 0.025", "gap = -0.5", "abutments.gap", "-0.5");
  expect_line_rejected(kBase + "\n[abutments.right]\ngap = \"-1 in\"\n", "abutments.right.gap", "-1 in",
                       "gap = \"-1 in\"");
}

TEST(BridgeFile, RejectsNegativeDamping) {
  expect_replacement_rejected("damping_ratio = 0.05", "damping_ratio = -0.5", "pier.damping_ratio", "-0.5");
  expect_replacement_rejected("damping_ratio = 0.05", "damping = -7", "pier.damping", "-7");
  expect_insertion_rejected("[abutments]", "damping = -8", "abutments.damping", "-8");
  expect_insertion_rejected("[abutments]", "equivalent_damping = -9", "abutments.equivalent_damping", "-9");
}

TEST(BridgeFile, RejectsRestitutionOutsideZeroToOne) {
  expect_replacement_rejected("restitution = 0.6", "restitution = 1.5", "abutments.restitution", "1.5");
  expect_replacement_rejected("restitution = 0.6", "restitution = -0.5", "abutments.restitution", "-0.5");
  expect_line_rejected(kBase + "\n[abutments.left]\nrestitution = 2\n", "abutments.left.restitution", "2",
                       "restitution = 2");
}

TEST(BridgeFile, RejectsNonPositiveTimeSteps) {
  expect_replacement_rejected("dt = 0.005", "dt = 0", "analysis.dt", "0");
  expect_replacement_rejected("dt = 0.005", "dt = -0.5", "analysis.dt", "-0.5");
  expect_insertion_rejected("[motion]", "dt = 0", "motion.dt", "0");
  expect_insertion_rejected("[motion]", "dt = \"-10 ms\"", "motion.dt", "-10 ms");
}

TEST(BridgeFile, RejectsNonPositiveDuration) {
  expect_replacement_rejected("duration = 10.0", "duration = 0", "motion.duration", "0");
  expect_replacement_rejected("duration = 10.0", "duration = -2", "motion.duration", "-2");
}

TEST(BridgeFile, RejectsThetaBelowStabilityLimit) {
  const auto r = expect_replacement_rejected("theta = 1.4", "theta = 1.2", "analysis.theta", "1.2");
  EXPECT_TRUE(contains(r.info.expected, "1.37")) << r.what;
  expect_replacement_rejected("theta = 1.4", "theta = 1.36", "analysis.theta", "1.36");
}

TEST(BridgeFile, RejectsOutputStrideBelowOne) {
  expect_insertion_rejected("[analysis]", "output_stride = 0", "analysis.output_stride", "0");
  expect_insertion_rejected("[analysis]", "output_stride = -3", "analysis.output_stride", "-3");
}

TEST(BridgeFile, RejectsOutputStrideTooLargeForItsType) {
  // 2^32 + 1 must not wrap around to a stride of 1.
  expect_insertion_rejected("[analysis]", "output_stride = 4294967297", "analysis.output_stride", "4294967297");
  const auto b = io::parse_bridge(insert_after(kBase, "[analysis]", "output_stride = 1000"), kName);
  EXPECT_EQ(b.analysis.output_stride, 1000);
}

TEST(BridgeFile, RejectsMissingOrUnreadableFile) {
  const std::string missing = "/nonexistent-bridgepound-dir/bridge.toml";
  try {
    (void)io::load_bridge_file(missing);
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.info().file, missing);
    EXPECT_TRUE(contains(e.what(), missing)) << e.what();
  }
  try {
    (void)io::load_bridge_file("/tmp");
    ADD_FAILURE() << "a folder was accepted as a bridge file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.info().file, "/tmp");
  }
}

TEST(BridgeFile, RejectsPierDampingGivenBothWays) {
  const std::string text = insert_after(kBase, "[pier]", "damping = 1000");
  const Rejection r = reject(text);
  ASSERT_TRUE(r.thrown);
  EXPECT_EQ(r.info.file, kName);
  const bool names_damping = r.info.key == "pier.damping" || r.info.key == "pier.damping_ratio";
  EXPECT_TRUE(names_damping) << r.what;
  const long line = r.info.key == "pier.damping" ? line_of(text, "damping = 1000") : line_of(text, "damping_ratio");
  EXPECT_EQ(r.info.line, line) << r.what;
  EXPECT_TRUE(contains(r.what, kName + ":" + std::to_string(line))) << r.what;
  EXPECT_TRUE(contains(r.what, "damping_ratio")) << r.what;
  EXPECT_TRUE(contains(r.what, "'" + r.info.key + "'")) << r.what;
}

TEST(BridgeFile, RejectsEquivalentDampingGivenBothWays) {
  {
    SCOPED_TRACE("[abutments]");
    std::string text = insert_after(kBase, "[abutments]", "equivalent_damping = 2.0e6");
    text = insert_after(text, "[abutments]", "equivalent_damping_ratio = 0.1");
    const auto r = expect_line_rejected(text, "abutments.equivalent_damping", "2.0e6", "equivalent_damping =");
    EXPECT_TRUE(contains(r.what, "equivalent_damping_ratio")) << r.what;
  }
  {
    SCOPED_TRACE("[abutments.left]");
    const std::string text =
        kBase + "\n[abutments.left]\nequivalent_damping = 3\nequivalent_damping_ratio = 0.1\n";
    const auto r = expect_line_rejected(text, "abutments.left.equivalent_damping", "3", "equivalent_damping = 3");
    EXPECT_TRUE(contains(r.what, "equivalent_damping_ratio")) << r.what;
  }
}

// ---------------------------------------------------------------------------------------
// Invalid TOML

TEST(BridgeFile, RejectsSyntaxErrorWithItsLine) {
  const std::string text = bptest::replace_once(kBase, "stiffness = 49300000.0", "stiffness = = 4");
  const Rejection r = reject(text);
  ASSERT_TRUE(r.thrown);
  EXPECT_EQ(r.info.file, kName);
  EXPECT_EQ(r.info.line, line_of(text, "stiffness = = 4"));
  EXPECT_TRUE(contains(r.what, kName + ":" + std::to_string(r.info.line))) << r.what;
  EXPECT_TRUE(contains(r.what, "TOML")) << r.what;
}

TEST(BridgeFile, RejectsUnterminatedTableHeaderWithItsLine) {
  const std::string text = bptest::replace_once(kBase, "[analysis]", "[analysis");
  const Rejection r = reject(text);
  ASSERT_TRUE(r.thrown);
  EXPECT_EQ(r.info.file, kName);
  EXPECT_EQ(r.info.line, line_of(text, "[analysis"));
  EXPECT_TRUE(contains(r.what, kName + ":" + std::to_string(r.info.line))) << r.what;
}

TEST(BridgeFile, RejectsDuplicateKeyWithItsLine) {
  const std::string text = insert_after(kBase, "[deck]", "mass = 1");
  const Rejection r = reject(text);
  ASSERT_TRUE(r.thrown);
  EXPECT_EQ(r.info.file, kName);
  EXPECT_EQ(r.info.line, line_of(text, "mass = 800000.0"));
  EXPECT_TRUE(contains(r.what, kName + ":" + std::to_string(r.info.line))) << r.what;
}

// ---------------------------------------------------------------------------------------
// --set overrides

TEST(BridgeFile, SetOverridesAreApplied) {
  const auto b = io::parse_bridge(kBase, kName,
                                  io::set_overrides({"abutments.stiffness=2e8", "abutments.left.gap=0.03",
                                                     "deck.mass = 9e5", "analysis.output_stride=4"}));
  EXPECT_EQ(b.left.stiffness_N_per_m, 2e8);
  EXPECT_EQ(b.right.stiffness_N_per_m, 2e8);
  EXPECT_EQ(b.left.tension_stiffness_N_per_m, 2e8);
  EXPECT_EQ(b.left.gap_m, 0.03);
  EXPECT_EQ(b.right.gap_m, 0.025);
  EXPECT_EQ(b.deck_mass_kg, 9e5);
  EXPECT_EQ(b.analysis.output_stride, 4);
}

TEST(BridgeFile, LaterSetOverridesWin) {
  const auto b = io::parse_bridge(kBase, kName, io::set_overrides({"deck.mass=1", "deck.mass=2"}));
  EXPECT_EQ(b.deck_mass_kg, 2.0);
}

TEST(BridgeFile, SetOverrideSuppliesAMissingValue) {
  const auto b = io::parse_bridge(bptest::replace_once(kBase, "gap = 0.025\n", ""), kName,
                                  io::set_overrides({"abutments.gap=0.04"}));
  EXPECT_EQ(b.left.gap_m, 0.04);
  EXPECT_EQ(b.right.gap_m, 0.04);
}

TEST(BridgeFile, SetOverrideThatIsNotTomlIsAString) {
  const auto b = io::parse_bridge(kBase, kName,
                                  io::set_overrides({"motion.source=builtin:sine?amplitude=1",
                                                     "title=A bridge with spaces", "abutments.gap=25 mm"}));
  EXPECT_EQ(b.motion.source, "builtin:sine?amplitude=1");
  EXPECT_EQ(b.title, "A bridge with spaces");
  EXPECT_DOUBLE_EQ(b.left.gap_m, 0.025);
  const auto q = io::parse_bridge(kBase, kName, io::set_overrides({"title=\"quoted\""}));
  EXPECT_EQ(q.title, "quoted");
}

TEST(BridgeFile, SetOverrideOfARelativeMotionIsTakenFromTheCurrentFolder) {
  const auto b = io::parse_bridge(kBase, kName, io::set_overrides({"motion.source=records/x.at2"}),
                                  "/data/bridges");
  EXPECT_EQ(fs::path(b.motion.source), fs::path("records/x.at2"));
}

TEST(BridgeFile, RejectsUnknownKeyViaSet) {
  const std::string set = "deck.colour=1";
  const auto r = expect_rejected(kBase, "--set " + set, 0, "deck.colour", "1", io::set_overrides({set}));
  EXPECT_TRUE(contains(r.what, "--set deck.colour=1")) << r.what;
  const std::string top = "colour=red";
  expect_rejected(kBase, "--set " + top, 0, "colour", "red", io::set_overrides({top}));
  const std::string side = "abutments.left.gapp=0.03";
  expect_rejected(kBase, "--set " + side, 0, "abutments.left.gapp", "0.03", io::set_overrides({side}));
}

TEST(BridgeFile, RejectsImpossibleValueViaSetNamingTheOption) {
  const std::string set = "deck.mass=-5";
  const auto r = expect_rejected(kBase, "--set " + set, 0, "deck.mass", "-5", io::set_overrides({set}));
  EXPECT_FALSE(contains(r.what, kName)) << "the value came from --set, not the file: " << r.what;
  expect_rejected(kBase, "--set abutments.gap=25 kg", 0, "abutments.gap", "25 kg",
                  io::set_overrides({"abutments.gap=25 kg"}));
}

TEST(BridgeFile, RejectsOptionOverrideNamingTheOption) {
  const auto r = expect_rejected(kBase, "--dt -1", 0, "analysis.dt", "-1", {{"analysis.dt=-1", "--dt -1"}});
  EXPECT_TRUE(contains(r.what, "--dt")) << r.what;
  expect_rejected(kBase, "--theta 1.2", 0, "analysis.theta", "1.2", {{"analysis.theta=1.2", "--theta 1.2"}});
}

TEST(BridgeFile, RejectsMalformedSet) {
  for (const std::string set : {"deck.mass", "=5", ""}) {
    SCOPED_TRACE(set);
    const Rejection r = reject(kBase, io::set_overrides({set}));
    ASSERT_TRUE(r.thrown);
    EXPECT_TRUE(contains(r.what, "--set " + set)) << r.what;
    EXPECT_TRUE(contains(r.what, "KEY=VALUE")) << r.what;
  }
}

TEST(BridgeFile, RejectsSetWithAnInvalidKey) {
  const Rejection r = reject(kBase, io::set_overrides({"deck mass=5"}));
  ASSERT_TRUE(r.thrown);
  EXPECT_TRUE(contains(r.what, "--set deck mass=5")) << r.what;
}

TEST(BridgeFile, RejectsSetIntoAValue) {
  const Rejection r = reject(kBase, io::set_overrides({"deck.mass.x=1"}));
  ASSERT_TRUE(r.thrown);
  EXPECT_EQ(r.info.file, "--set deck.mass.x=1");
  EXPECT_TRUE(contains(r.info.key, "deck.mass")) << r.what;
  EXPECT_TRUE(contains(r.what, "--set deck.mass.x=1")) << r.what;
}

// ---- Fuzzing findings (fuzz/README.md) ---------------------------------------------------

// Finding B1: the pier damping 2 zeta sqrt(k m) was infinite for a finite (if absurd)
// stiffness and mass, and reached the model as an infinite dashpot; it was then blamed on
// pier.damping_ratio. The absurd values are refused where they are written.
TEST(FuzzRegression, APierDampingThatOverflowsIsRefused) {
  const Rejection r = reject(kBase, io::set_overrides({"pier.stiffness=1e308"}));
  ASSERT_TRUE(r.thrown);
  EXPECT_EQ(r.info.key, "pier.stiffness");
  EXPECT_TRUE(contains(r.what, "at most 1e+16 N/m")) << r.what;
  const Rejection m = reject(bptest::replace_once(kBase, "damping_ratio = 0.05", "damping = 1e6"),
                             io::set_overrides({"deck.mass=1.7e308"}));
  ASSERT_TRUE(m.thrown);
  EXPECT_EQ(m.info.key, "deck.mass") << "blamed on the key that holds it";
  // The largest values allowed do not overflow anything derived from them.
  EXPECT_NO_THROW((void)io::parse_bridge(kBase, kName, io::set_overrides({"pier.stiffness=1e16", "deck.mass=1e12"})));
}

// Finding B2: the same for model 3's damper given as a ratio.
TEST(FuzzRegression, AnEquivalentDampingThatOverflowsIsRefused) {
  const Rejection side = reject(kBase, io::set_overrides({"abutments.left.equivalent_damping_ratio=1e303"}));
  ASSERT_TRUE(side.thrown);
  EXPECT_EQ(side.info.key, "abutments.left.equivalent_damping_ratio");
  EXPECT_EQ(side.info.file, "--set abutments.left.equivalent_damping_ratio=1e303");
  const Rejection both = reject(kBase, io::set_overrides({"abutments.equivalent_damping_ratio=1e303"}));
  ASSERT_TRUE(both.thrown);
  EXPECT_EQ(both.info.key, "abutments.equivalent_damping_ratio");
  EXPECT_NO_THROW((void)io::parse_bridge(kBase, kName, io::set_overrides({"abutments.equivalent_damping_ratio=0.2"})));
}

}  // namespace

namespace {

/// A sweep parses its bridge file once and applies each case's overrides to it (BridgeCases):
/// every case must equal a fresh parse, a case must not see an earlier case's overrides, and
/// an error must name the line of the bridge file (toml++ drops source regions on a copy).
TEST(BridgeCases, EachCaseEqualsAFreshParseAndLeavesNothingBehind) {
  io::BridgeCases cases(kBase, kName);
  const std::vector<std::vector<io::Override>> sets = {
      {{"abutments.gap=0.03", "vary"}, {"abutments.left.restitution=0.4", "vary"}},
      {},
      {{"analysis.dt=0.001", "set"}, {"motion.source=builtin:quiet?duration=2&dt=0.01", "motions"}},
      {{"abutments.right.mass=3.0e5", "vary"}},
      {},
  };
  for (const auto& o : sets) {
    const auto fresh = io::parse_bridge(kBase, kName, o);
    const auto b = cases.instantiate(o);
    EXPECT_EQ(b.left.gap_m, fresh.left.gap_m);
    EXPECT_EQ(b.right.gap_m, fresh.right.gap_m);
    EXPECT_EQ(*b.left.restitution, *fresh.left.restitution);
    EXPECT_EQ(*b.right.restitution, *fresh.right.restitution);
    EXPECT_EQ(*b.right.mass_kg, *fresh.right.mass_kg);
    EXPECT_EQ(b.analysis.dt_s, fresh.analysis.dt_s);
    EXPECT_EQ(b.motion.source, fresh.motion.source);
    ASSERT_EQ(b.origins.size(), fresh.origins.size());
    for (const auto& [key, where] : fresh.origins) {
      ASSERT_TRUE(b.origins.count(key)) << key;
      EXPECT_EQ(b.origins.at(key).file, where.file) << key;
      EXPECT_EQ(b.origins.at(key).line, where.line) << key;
    }
  }
  const auto last = cases.instantiate({});
  EXPECT_EQ(last.left.gap_m, 0.025) << "the first case's override was taken back";
  EXPECT_EQ(last.right.mass_kg, 2.0e5);
}

/// The overrides every case of a sweep shares ([set], the duration, a single motion) are
/// applied once, when the parsed file is made: a case is then a fresh parse of the shared
/// overrides followed by its own, quoting the shared ones as written where they are wrong.
TEST(BridgeCases, SharedOverridesComeBeforeEachCasesOwn) {
  const std::vector<io::Override> shared = {{"analysis.dt=0.001", "study: [set] analysis.dt = 0.001"},
                                            {"abutments.gap=0.03", "study: [set] abutments.gap = 0.03"}};
  io::BridgeCases cases(kBase, kName, ".", shared);
  const std::vector<std::vector<io::Override>> own = {
      {{"abutments.left.restitution=0.4", "vary"}}, {}, {{"abutments.left.gap=0.02", "vary"}}};
  for (const auto& o : own) {
    std::vector<io::Override> all = shared;
    all.insert(all.end(), o.begin(), o.end());
    const auto fresh = io::parse_bridge(kBase, kName, all);
    const auto b = cases.instantiate(o);
    EXPECT_EQ(b.analysis.dt_s, 0.001);
    EXPECT_EQ(b.left.gap_m, fresh.left.gap_m);
    EXPECT_EQ(b.right.gap_m, 0.03);
    EXPECT_EQ(*b.left.restitution, *fresh.left.restitution);
    ASSERT_EQ(b.origins.size(), fresh.origins.size());
    for (const auto& [key, where] : fresh.origins) {
      ASSERT_TRUE(b.origins.count(key)) << key;
      EXPECT_EQ(b.origins.at(key).file, where.file) << key;
      EXPECT_EQ(b.origins.at(key).line, where.line) << key;
    }
  }
  EXPECT_EQ(cases.instantiate({}).left.gap_m, 0.03) << "a case's own override was taken back, not the shared one";
  // A wrong shared value: rejected as it is applied, with the text the study gave.
  const std::vector<io::Override> wrong = {{"analysis.dt=-1", "study: [set] analysis.dt = -1"}};
  InputErrorInfo fresh;
  try {
    (void)io::parse_bridge(kBase, kName, wrong);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    fresh = e.info();
  }
  try {
    io::BridgeCases bad(kBase, kName, ".", wrong);
    (void)bad.instantiate({});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.info().file, fresh.file);
    EXPECT_EQ(e.info().key, "analysis.dt");
    EXPECT_EQ(e.info().value, "-1");
  }
}

/// A sweep's values recur from case to case, and BridgeCases keeps each override as parsed
/// and moves its value in and out of the table: a value used again, the same override twice
/// in one case, a table the override creates ([abutments.left] is not in the file) and a
/// rejected value must each give what a fresh parse gives, every time they recur.
TEST(BridgeCases, RecurringOverridesEqualAFreshParseEachTime) {
  io::BridgeCases cases(kBase, kName);
  const io::Override gap{"abutments.gap=0.03", "study: vary abutments.gap"};
  const io::Override left{"abutments.left.restitution=0.4", "study: vary abutments.left.restitution"};
  const io::Override wrong{"abutments.left.restitution=1.5", "study: vary abutments.left.restitution"};
  const std::vector<std::vector<io::Override>> sets = {{gap, left}, {left}, {gap, gap}, {gap, left}, {left, gap},
                                                       {wrong},     {gap},  {wrong, gap}, {left, left}, {gap, left}};
  for (std::size_t c = 0; c < sets.size(); ++c) {
    const auto& o = sets[c];
    std::optional<bridgepound::model::BridgeSpec> fresh;
    std::string fresh_error;
    try {
      fresh = io::parse_bridge(kBase, kName, o);
    } catch (const InputError& e) {
      fresh_error = e.what();
    }
    if (!fresh) {
      try {
        (void)cases.instantiate(o);
        ADD_FAILURE() << "case " << c << ": expected an InputError";
      } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), fresh_error) << "case " << c;
        EXPECT_NE(fresh_error.find("1.5"), std::string::npos) << fresh_error;
      }
      continue;
    }
    const auto b = cases.instantiate(o);
    EXPECT_EQ(b.left.gap_m, fresh->left.gap_m) << "case " << c;
    EXPECT_EQ(b.right.gap_m, fresh->right.gap_m) << "case " << c;
    EXPECT_EQ(*b.left.restitution, *fresh->left.restitution) << "case " << c;
    EXPECT_EQ(*b.right.restitution, *fresh->right.restitution) << "case " << c;
    ASSERT_EQ(b.origins.size(), fresh->origins.size()) << "case " << c;
    for (const auto& [key, where] : fresh->origins) {
      ASSERT_TRUE(b.origins.count(key)) << key;
      EXPECT_EQ(b.origins.at(key).file, where.file) << "case " << c << ": " << key;
      EXPECT_EQ(b.origins.at(key).line, where.line) << "case " << c << ": " << key;
    }
  }
  const auto last = cases.instantiate({});
  EXPECT_EQ(last.left.gap_m, 0.025) << "every override was taken back";
  EXPECT_EQ(*last.left.restitution, 0.6);
  EXPECT_EQ(last.origins.count("abutments.left.restitution"), 1u);
  EXPECT_EQ(last.origins.at("abutments.left.restitution").file, kName);
}

TEST(BridgeCases, ErrorsNameTheBridgeFilesLineAfterEarlierCases) {
  const std::string text = bptest::replace_once(kBase, "stiffness = 150000000.0", "stiffness = \"3 furlongs\"");
  InputErrorInfo fresh;
  std::string fresh_message;
  try {
    (void)io::parse_bridge(text, kName, {{"abutments.gap=0.03", "vary"}});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    fresh = e.info();
    fresh_message = e.what();
  }
  ASSERT_GT(fresh.line, 0);
  io::BridgeCases cases(text, kName);
  for (int k = 0; k < 3; ++k) {  // the same error each time: nothing of a failed case stays
    try {
      (void)cases.instantiate({{"abutments.gap=0.03", "vary"}});
      FAIL() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.info().file, fresh.file);
      EXPECT_EQ(e.info().line, fresh.line);
      EXPECT_EQ(e.info().key, fresh.key);
      EXPECT_EQ(std::string(e.what()), fresh_message);
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------
// An override that a more specific key of the file would shadow sets every side it stands for.

namespace shadowing {

std::string per_side_gaps() {
  return kBase + "\n[abutments.left]\ngap = 0.01\n\n[abutments.right]\ngap = 0.02\n";
}

TEST(BridgeFile, ACommonOverrideSetsEverySideTheFileGaveItsOwn) {
  const auto file = io::parse_bridge(per_side_gaps(), kName);
  EXPECT_EQ(file.left.gap_m, 0.01);
  EXPECT_EQ(file.right.gap_m, 0.02);
  const auto b = io::parse_bridge(per_side_gaps(), kName, io::set_overrides({"abutments.gap=0.05"}));
  EXPECT_EQ(b.left.gap_m, 0.05);
  EXPECT_EQ(b.right.gap_m, 0.05);
}

TEST(BridgeFile, AMoreSpecificOverrideStillWinsWhateverTheOrder) {
  for (const auto& o : {std::vector<std::string>{"abutments.gap=0.05", "abutments.left.gap=0.03"},
                        std::vector<std::string>{"abutments.left.gap=0.03", "abutments.gap=0.05"}}) {
    const auto b = io::parse_bridge(per_side_gaps(), kName, io::set_overrides(o));
    EXPECT_EQ(b.left.gap_m, 0.03) << o[0];
    EXPECT_EQ(b.right.gap_m, 0.05) << o[0];
  }
}

TEST(BridgeFile, AnOverrideGivenTheOtherWayReplacesTheFilesValue) {
  // pier.damping over the file's damping_ratio: no "not both" error, the override counts.
  const auto p = io::parse_bridge(kBase, kName, io::set_overrides({"pier.damping=1e5"}));
  EXPECT_FALSE(p.pier_damping_ratio.has_value());
  EXPECT_EQ(p.pier_damping(), 1e5);
  // A common damper over sides that give a ratio: every side takes the override.
  const std::string sides = kBase + "\n[abutments.left]\nequivalent_damping_ratio = 0.1\n";
  const auto b = io::parse_bridge(sides, kName, io::set_overrides({"abutments.equivalent_damping=3e6"}));
  EXPECT_FALSE(b.left.equivalent_damping_ratio.has_value());
  EXPECT_EQ(b.left.equivalent_damping_N_s_per_m, 3e6);
  EXPECT_EQ(b.right.equivalent_damping_N_s_per_m, 3e6);
  // Written both ways in the file itself stays an error.
  const std::string both = insert_after(kBase, "[pier]", "damping = 1e5");
  EXPECT_THROW(io::parse_bridge(both, kName), InputError);
}

TEST(BridgeFile, TheInitialStateOfEachSideFollowsACommonOverrideToo) {
  const std::string text = kBase + "\n[initial.left]\nabutment_velocity = 0.1\n";
  const auto b = io::parse_bridge(text, kName, io::set_overrides({"initial.abutment_velocity=0.4"}));
  EXPECT_EQ(b.left.initial_velocity_m_s, 0.4);
  EXPECT_EQ(b.right.initial_velocity_m_s, 0.4);
}

TEST(BridgeCases, ACaseOverrideThatClearsASideIsUndoneForTheNextCase) {
  io::BridgeCases cases(per_side_gaps(), kName);
  const auto a = cases.instantiate({{"abutments.gap=0.05", "[vary] abutments.gap = 0.05"}});
  EXPECT_EQ(a.left.gap_m, 0.05);
  EXPECT_EQ(a.right.gap_m, 0.05);
  const auto b = cases.instantiate({});
  EXPECT_EQ(b.left.gap_m, 0.01);
  EXPECT_EQ(b.right.gap_m, 0.02);
  // ... and equals a fresh parse, side by side.
  const auto c = cases.instantiate({{"abutments.gap=0.07", "x"}});
  const auto d = io::parse_bridge(per_side_gaps(), kName, {{"abutments.gap=0.07", "x"}});
  EXPECT_EQ(c.left.gap_m, d.left.gap_m);
  EXPECT_EQ(c.right.gap_m, d.right.gap_m);
}

}  // namespace shadowing

// ---------------------------------------------------------------------------------------
// Integrator parameters that the integrator in use does not read are said, not dropped.

TEST(BridgeFile, AParameterOfAnotherIntegratorIsAWarningNamingItsLine) {
  const std::string text = bptest::replace_once(kBase, "integrator = \"wilson-theta\"\n", "");
  const auto b = io::parse_bridge(text, kName);
  EXPECT_EQ(b.analysis.integrator, bridgepound::model::IntegratorKind::kExact) << "the default";
  ASSERT_EQ(b.warnings.size(), 1u);
  const std::string where = "bad.toml:" + std::to_string(line_of(text, "theta = 1.4"));
  EXPECT_NE(b.warnings[0].find(where), std::string::npos) << b.warnings[0];
  EXPECT_NE(b.warnings[0].find("analysis.theta = 1.4 has no effect"), std::string::npos) << b.warnings[0];
  EXPECT_NE(b.warnings[0].find("\"exact\" (the default)"), std::string::npos) << b.warnings[0];
  // From an option, it names the option.
  const auto o = io::parse_bridge(kBase, kName, {{"analysis.alpha=-0.1", "--alpha -0.1"}});
  ASSERT_EQ(o.warnings.size(), 1u);
  EXPECT_EQ(o.warnings[0].rfind("--alpha -0.1: analysis.alpha = -0.1 has no effect", 0), 0u) << o.warnings[0];
  EXPECT_TRUE(io::parse_bridge(kBase, kName).warnings.empty()) << "Wilson's theta with Wilson";
}

TEST(BridgeFile, ThetaAboveTenIsRejected) {
  const std::string text = bptest::replace_once(kBase, "theta = 1.4", "theta = 1e300");
  try {
    io::parse_bridge(text, kName);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.info().key, "analysis.theta");
    EXPECT_EQ(e.info().line, line_of(text, "theta = 1e300"));
    EXPECT_NE(e.info().expected.find("<= 10"), std::string::npos) << e.what();
  }
}

TEST(BridgeFile, Model3WithoutItsDamperIsAnErrorUnlessZeroIsWritten) {
  namespace model = bridgepound::model;
  const auto b = io::parse_bridge(kBase, kName);
  try {
    model::build_model(b, model::ModelKind::kEquivalentDamper);
    FAIL() << "model 3 without a damper ran";
  } catch (const InputError& e) {
    EXPECT_EQ(e.info().key, "abutments.left.equivalent_damping");
    EXPECT_NE(e.info().expected.find("equivalent_damping = 0"), std::string::npos) << e.what();
  }
  for (const char* given : {"equivalent_damping = 0", "equivalent_damping_ratio = 0.05"}) {
    const auto g = io::parse_bridge(insert_after(kBase, "[abutments]", given), kName);
    EXPECT_NO_THROW(model::build_model(g, model::ModelKind::kEquivalentDamper)) << given;
  }
  // One side without: named.
  const auto one = io::parse_bridge(kBase + "\n[abutments.right]\nequivalent_damping = 1e6\n", kName);
  try {
    model::build_model(one, model::ModelKind::kEquivalentDamper);
    FAIL() << "the left side's damper was missing";
  } catch (const InputError& e) {
    EXPECT_EQ(e.info().key, "abutments.left.equivalent_damping");
  }
}

TEST(BridgeFile, ADampingRatioSaysWhichBasisItIsOn) {
  namespace model = bridgepound::model;
  const std::string ratio = insert_after(kBase, "[abutments]", "equivalent_damping_ratio = 0.03");
  const double md = 8e5, kp = 4.93e7, ka = 1.5e8;
  const auto abut = io::parse_bridge(ratio, kName);
  EXPECT_EQ(abut.damping_basis, model::DampingBasis::kDeckOnAbutment) << "the default";
  EXPECT_DOUBLE_EQ(model::equivalent_damping(abut, abut.right), 0.03 * 2 * std::sqrt(ka * md));
  const auto pier = io::parse_bridge(insert_after(ratio, "[abutments]", "equivalent_damping_basis = \"deck-on-pier\""), kName);
  EXPECT_DOUBLE_EQ(model::equivalent_damping(pier, pier.right), 0.03 * 2 * std::sqrt(kp * md)) << "the source study's";
  const auto both =
      io::parse_bridge(insert_after(ratio, "[abutments]", "equivalent_damping_basis = \"deck-on-pier-and-abutment\""), kName);
  EXPECT_DOUBLE_EQ(model::equivalent_damping(both, both.left), 0.03 * 2 * std::sqrt((kp + ka) * md));
  expect_insertion_rejected("[abutments]", "equivalent_damping_basis = \"deck\"", "abutments.equivalent_damping_basis",
                            "deck");
}
