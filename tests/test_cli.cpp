// The command line (interface.md, "Command line"): bad input exits with status 2, names the
// file, line, key and value on stderr, prints nothing on stdout and leaves no output folder
// (finished or half-written) behind; good input writes a new results folder.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include "support.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kCli = BRIDGEPOUND_CLI;
const std::string kExample = std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-span-overcrossing.toml";

/// A valid bridge file with a short, quiet record so that runs take no time.
const std::string kBridge = R"(title = "CLI test bridge"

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

[motion]
source = "builtin:quiet?duration=1&dt=0.01"

[initial]
deck_velocity = 0.5

[analysis]
integrator = "wilson-theta"
theta = 1.4
dt = 0.01
)";


/// 1-based number of the first line that starts with `needle`.
long line_of(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string line;
  for (long n = 1; std::getline(in, line); ++n)
    if (line.rfind(needle, 0) == 0) return n;
  ADD_FAILURE() << "no line starts with '" << needle << "'";
  return 0;
}

void write(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << file;
}

/// Single-quoted for /bin/sh.
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (int i = 0;; ++i) {
      root_ = fs::path("/tmp") / ("bridgepound-cli-" + name + "-" + std::to_string(::getpid()) + "-" + std::to_string(i));
      if (fs::create_directory(root_)) break;
      ASSERT_LT(i, 1000) << "cannot create a temporary folder under /tmp";
    }
    work_ = root_ / "work";
    capture_ = root_ / "capture";
    fs::create_directory(work_);
    fs::create_directory(capture_);
  }

  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  /// Runs the program in the work folder.
  Result run(const std::vector<std::string>& args) const {
    std::string cmd = "cd ";
    cmd += quote(work_.string());
    cmd += " && ";
    cmd += quote(kCli);
    for (const auto& a : args) {
      cmd += ' ';
      cmd += quote(a);
    }
    cmd += " >";
    cmd += quote((capture_ / "stdout").string());
    cmd += " 2>";
    cmd += quote((capture_ / "stderr").string());
    cmd += " </dev/null";
    Result r;
    const int raw = std::system(cmd.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = bptest::slurp(capture_ / "stdout");
    r.err = bptest::slurp(capture_ / "stderr");
    return r;
  }

  /// Writes an input file into the work folder.
  void input(const std::string& name, const std::string& text) const { write(work_ / name, text); }

  /// Names of what the work folder (or `dir` under it) holds, hidden entries included.
  std::set<std::string> entries(const fs::path& dir = {}) const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir.empty() ? work_ : dir)) names.insert(e.path().filename().string());
    return names;
  }

  /// Everything below the work folder whose name has ".partial-" in it (staging folders).
  std::vector<std::string> staging_left() const {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(work_))
      if (contains(e.path().filename().string(), ".partial-")) found.push_back(e.path().string());
    return found;
  }

  /// Exit status 2, nothing on stdout, every needle on stderr, and the work folder holds
  /// exactly what it held before (no results, no staging folder).
  void expect_rejected(const Result& r, const std::set<std::string>& before,
                       const std::vector<std::string>& needles) const {
    EXPECT_EQ(r.status, 2) << "stderr: " << r.err << "\nstdout: " << r.out;
    EXPECT_EQ(r.out, "") << "nothing is printed as a result after an error";
    for (const auto& n : needles) EXPECT_TRUE(contains(r.err, n)) << "'" << n << "' not in stderr: " << r.err;
    EXPECT_EQ(entries(), before) << "stderr: " << r.err;
    EXPECT_TRUE(staging_left().empty()) << staging_left().front();
  }

  /// A bad bridge file "bad.toml" run with model M and the extra arguments is rejected,
  /// naming each needle.
  void expect_bad_file(const std::string& text, const std::vector<std::string>& needles,
                       const std::vector<std::string>& extra = {}, const std::string& model = "1") const {
    input("bad.toml", text);
    const auto before = entries();
    std::vector<std::string> args = {"run", "bad.toml", "--model", model};
    args.insert(args.end(), extra.begin(), extra.end());
    expect_rejected(run(args), before, needles);
  }

  /// The new result folders in the work folder after a run (not hidden, not `before`).
  std::vector<fs::path> new_folders(const std::set<std::string>& before) const {
    std::vector<fs::path> v;
    for (const auto& name : entries())
      if (!before.count(name) && name[0] != '.' && fs::is_directory(work_ / name)) v.push_back(work_ / name);
    return v;
  }

  fs::path root_, work_, capture_;
};

/// "FILE:LINE" of `needle` in the document `text`.
std::string at(const std::string& file, const std::string& text, const std::string& needle) {
  return file + ":" + std::to_string(line_of(text, needle));
}

// ---------------------------------------------------------------------------------------
// Bad bridge files

TEST_F(Cli, UnknownTopLevelKeyIsRejected) {
  const std::string text = "colour = \"red\"\n" + kBridge;
  expect_bad_file(text, {at("bad.toml", text, "colour"), "colour", "red"});
}

TEST_F(Cli, UnknownKeyInTableIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "[pier]\n", "[pier]\nstifness = 4e7\n");
  expect_bad_file(text, {at("bad.toml", text, "stifness"), "pier.stifness", "4e7"});
}

TEST_F(Cli, UnknownKeyInSideTableIsRejected) {
  const std::string text = kBridge + "\n[abutments.left]\ngapp = 0.03\n";
  expect_bad_file(text, {at("bad.toml", text, "gapp"), "abutments.left.gapp", "0.03"});
}

TEST_F(Cli, StringWhereNumberIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "mass = 8.0e5", "mass = \"heavy\"");
  expect_bad_file(text, {at("bad.toml", text, "mass = \"heavy\""), "deck.mass", "heavy"});
}

TEST_F(Cli, TableWhereValueIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "stiffness = 4.93e7", "stiffness = { value = 4.93e7 }");
  expect_bad_file(text, {at("bad.toml", text, "stiffness = {"), "pier.stiffness"});
}

TEST_F(Cli, NumberWhereStringIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "title = \"CLI test bridge\"", "title = 42");
  expect_bad_file(text, {at("bad.toml", text, "title"), "title", "42"});
}

TEST_F(Cli, MissingDeckMassIsRejected) {
  expect_bad_file(bptest::replace_once(kBridge, "mass = 8.0e5\n", ""), {"bad.toml", "deck.mass", "missing"});
}

TEST_F(Cli, MissingPierStiffnessIsRejected) {
  expect_bad_file(bptest::replace_once(kBridge, "stiffness = 4.93e7\n", ""), {"bad.toml", "pier.stiffness", "missing"});
}

TEST_F(Cli, AbutmentGapForOneSideOnlyIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "gap = 0.025\n", "") + "\n[abutments.left]\ngap = 0.03\n";
  expect_bad_file(text, {"bad.toml", "abutments.right.gap", "missing"});
}

TEST_F(Cli, MissingAbutmentStiffnessIsRejected) {
  expect_bad_file(bptest::replace_once(kBridge, "stiffness = 1.5e8\n", ""), {"bad.toml", "stiffness", "abutments.stiffness"});
}

TEST_F(Cli, NonPositiveMassIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "mass = 8.0e5", "mass = -8.0e5");
  expect_bad_file(text, {at("bad.toml", text, "mass = -8.0e5"), "deck.mass", "-8.0e5"});
}

TEST_F(Cli, NegativeGapIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "gap = 0.025", "gap = -0.025");
  expect_bad_file(text, {at("bad.toml", text, "gap = -0.025"), "abutments.gap", "-0.025"});
}

TEST_F(Cli, RestitutionAboveOneIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "restitution = 0.6", "restitution = 1.2");
  expect_bad_file(text, {at("bad.toml", text, "restitution"), "abutments.restitution", "1.2"});
}

TEST_F(Cli, ThetaBelowLimitInFileIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "theta = 1.4", "theta = 1.3");
  expect_bad_file(text, {at("bad.toml", text, "theta"), "analysis.theta", "1.3"});
}

TEST_F(Cli, DampingGivenBothWaysIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "damping_ratio = 0.05", "damping_ratio = 0.05\ndamping = 1e5");
  expect_bad_file(text, {"bad.toml:", "pier.damping", "damping_ratio"});
}

TEST_F(Cli, UnknownUnitIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "gap = 0.025", "gap = \"3 furlongs\"");
  expect_bad_file(text, {at("bad.toml", text, "gap ="), "abutments.gap", "3 furlongs"});
}

TEST_F(Cli, DimensionallyWrongUnitIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "gap = 0.025", "gap = \"25 kg\"");
  expect_bad_file(text, {at("bad.toml", text, "gap ="), "abutments.gap", "25 kg"});
}

TEST_F(Cli, UnitsInTheFileAreAccepted) {
  std::string text = bptest::replace_once(kBridge, "stiffness = 4.93e7", "stiffness = \"280 kip/in\"");
  text = bptest::replace_once(text, "gap = 0.025", "gap = \"1 in\"");
  input("units.toml", text);
  const auto before = entries();
  const auto r = run({"run", "units.toml", "--model", "1", "--no-history"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(new_folders(before).size(), 1u);
}

TEST_F(Cli, TomlSyntaxErrorIsRejectedWithItsLine) {
  const std::string text = bptest::replace_once(kBridge, "dt = 0.01", "dt = = 0.01");
  expect_bad_file(text, {at("bad.toml", text, "dt = = 0.01")});
}

TEST_F(Cli, TheTwoFrameExampleRunsStreamsItsEventsAndExports) {
  // `run` streams history.csv and events.csv (HistoryCsv, EventsCsv): a column per mass, each
  // event's element by name; the console a line per frame, hinge and abutment; export and
  // calibrate take it, a sweep refuses it (exit 2).
  input("frames.toml", bptest::slurp(std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-frame-bridge.toml"));
  const auto r = run({"run", "frames.toml", "--model", "2", "--out", "res", "--units", "us"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("frame_1: peak |x|"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("hinge (classical-impact, gap 1.5 in)"), std::string::npos) << r.out;
  const std::string history = bptest::slurp(work_ / "res" / "history.csv");
  EXPECT_EQ(history.rfind("t_s,abut_left_x_m,abut_left_v_m_s,frame_1_x_m,frame_1_v_m_s,frame_2_x_m,", 0), 0u);
  EXPECT_NE(history.substr(0, history.find('\n')).find(",plastic_J,balance_residual_J"), std::string::npos);
  const std::string events = bptest::slurp(work_ / "res" / "events.csv");
  EXPECT_EQ(events.rfind("t_s,element,kind,", 0), 0u);
  for (const char* e : {",hinge,impact,", ",hinge_restrainer,taut,", ",frame_2_pier,yield,", ",abutment_left,impact,"})
    EXPECT_NE(events.find(e), std::string::npos) << e;
  const auto j = nlohmann::json::parse(bptest::slurp(work_ / "res" / "summary.json"));
  EXPECT_EQ(j["frames"].size(), 2u);
  EXPECT_LT(j["energy"]["balance_error_rel"].get<double>(), 1e-10);
  EXPECT_EQ(run({"export", "opensees", "frames.toml", "--model", "1", "--out", "model.tcl"}).status, 0);
  EXPECT_EQ(run({"calibrate", "frames.toml", "--out", "cal"}).status, 0);
  input("study.toml", "bridge = \"frames.toml\"\nmodels = [1]\n[vary]\n\"abutments.gap\" = [0.02, 0.03]\n");
  const auto s = run({"sweep", "study.toml", "--out", "sw"});
  EXPECT_EQ(s.status, 2);
  EXPECT_NE(s.err.find("key 'frames'"), std::string::npos) << s.err;
}

// ---------------------------------------------------------------------------------------
// --set

TEST_F(Cli, SetOverridesAreApplied) {
  input("b.toml", kBridge);
  const auto r = run({"run", "b.toml", "--model", "1", "--out", "res", "--set", "analysis.dt=0.005", "--set",
                      "motion.source=builtin:quiet?duration=0.5&dt=0.005"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(bptest::slurp(work_ / "res" / "summary.json"));
  EXPECT_DOUBLE_EQ(j["integrator"]["dt_s"].get<double>(), 0.005);
  EXPECT_EQ(j["motion"]["source"], "builtin:quiet?duration=0.5&dt=0.005");
  EXPECT_NEAR(j["duration_s"].get<double>(), 0.5, 1e-9);
}

TEST_F(Cli, SetValueThatIsNotTomlIsTakenAsAString) {
  input("b.toml", kBridge);
  const auto r = run({"run", "b.toml", "--model", "1", "--out", "res", "--no-history", "--duration", "1", "--set",
                      "motion.source=builtin:sine?amplitude=1"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(bptest::slurp(work_ / "res" / "summary.json"));
  EXPECT_EQ(j["motion"]["source"], "builtin:sine?amplitude=1");
  EXPECT_FALSE(fs::exists(work_ / "res" / "history.csv")) << "--no-history";
  EXPECT_TRUE(fs::exists(work_ / "res" / "events.csv"));
}

TEST_F(Cli, UnknownKeyViaSetIsRejected) {
  expect_bad_file(kBridge, {"--set deck.colour=1", "deck.colour"}, {"--set", "deck.colour=1"});
}

TEST_F(Cli, ImpossibleValueViaSetIsRejected) {
  expect_bad_file(kBridge, {"--set abutments.left.gap=-0.1", "abutments.left.gap", "-0.1"},
                  {"--set", "abutments.left.gap=-0.1"});
}

TEST_F(Cli, MalformedSetIsRejected) {
  expect_bad_file(kBridge, {"--set deck.mass", "KEY=VALUE"}, {"--set", "deck.mass"});
}

// ---------------------------------------------------------------------------------------
// Command-line options

TEST_F(Cli, UnknownModelIsRejected) {
  expect_bad_file(kBridge, {"--model", "4"}, {}, "4");
}

TEST_F(Cli, NegativeDtIsRejected) {
  expect_bad_file(kBridge, {"--dt", "-1", "analysis.dt"}, {"--dt", "-1"});
}

TEST_F(Cli, ZeroDurationIsRejected) {
  expect_bad_file(kBridge, {"--duration", "0"}, {"--duration", "0"});
}

TEST_F(Cli, ThetaBelowLimitIsRejected) {
  expect_bad_file(kBridge, {"--theta", "1.2"}, {"--theta", "1.2"});
}

TEST_F(Cli, UnknownOptionIsRejected) {
  expect_bad_file(kBridge, {"--frobnicate"}, {"--frobnicate"});
}

TEST_F(Cli, MissingModelIsRejected) {
  input("b.toml", kBridge);
  const auto before = entries();
  expect_rejected(run({"run", "b.toml"}), before, {"--model"});
}

TEST_F(Cli, MissingBridgeFileIsRejected) {
  const auto before = entries();
  expect_rejected(run({"run", "nosuch.toml", "--model", "1"}), before, {"nosuch.toml"});
}

TEST_F(Cli, MissingRecordFileIsRejected) {
  const std::string text =
      bptest::replace_once(kBridge, "source = \"builtin:quiet?duration=1&dt=0.01\"", "source = \"records/missing.at2\"");
  expect_bad_file(text, {"missing.at2", "motion.source"});
}

TEST_F(Cli, MissingRecordViaMotionOptionIsRejected) {
  expect_bad_file(kBridge, {"nosuch.at2", "motion.source"}, {"--motion", "nosuch.at2"});
}

TEST_F(Cli, UnknownBuiltinMotionIsRejected) {
  expect_bad_file(kBridge, {"--motion builtin:nosuch", "motion.source", "'builtin:nosuch'"},
                  {"--motion", "builtin:nosuch"});
}

TEST_F(Cli, BadBuiltinParameterViaSetIsRejected) {
  expect_bad_file(kBridge, {"--set motion.source=builtin:sine?amplitude=x", "motion.source"},
                  {"--set", "motion.source=builtin:sine?amplitude=x"});
}

TEST_F(Cli, DurationLongerThanRecordIsRejected) {
  // The record is 1 s long; the message names the option that asked for more.
  expect_bad_file(kBridge, {"--duration 5", "motion.duration", "'5'"}, {"--duration", "5"});
}

TEST_F(Cli, DurationLongerThanRecordInTheFileIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "[motion]\n", "[motion]\nduration = 5\n");
  expect_bad_file(text, {"bad.toml", "motion.duration", "'5'"});
}

TEST_F(Cli, Model2WithoutAbutmentMassIsRejected) {
  expect_bad_file(bptest::replace_once(kBridge, "mass = 2.0e5\n", ""), {"bad.toml", "abutments.left.mass"}, {}, "2");
}

TEST_F(Cli, Model2WithoutRightAbutmentMassIsRejected) {
  const std::string text = bptest::replace_once(kBridge, "mass = 2.0e5\n", "") + "\n[abutments.left]\nmass = 2.0e5\n";
  expect_bad_file(text, {"bad.toml", "abutments.right.mass"}, {}, "classical-impact");
}

TEST_F(Cli, Model2WithoutRestitutionIsRejected) {
  expect_bad_file(bptest::replace_once(kBridge, "restitution = 0.6\n", ""), {"bad.toml", "restitution"}, {}, "2");
}

TEST_F(Cli, Model1DoesNotNeedAbutmentMass) {
  std::string text = bptest::replace_once(kBridge, "mass = 2.0e5\n", "");
  text = bptest::replace_once(text, "restitution = 0.6\n", "");
  input("b.toml", text);
  const auto r = run({"run", "b.toml", "--model", "gap-spring", "--out", "res"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(work_ / "res" / "summary.json"));
}

// ---------------------------------------------------------------------------------------
// Output folders

TEST_F(Cli, ExampleRunWritesResultsIntoANewFolder) {
  const auto before = entries();
  const auto r = run({"run", kExample, "--model", "1", "--duration", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto folders = new_folders(before);
  ASSERT_EQ(folders.size(), 1u);
  const fs::path dir = folders[0];
  EXPECT_EQ(dir.filename().string().rfind("two-span-overcrossing", 0), 0u) << "named after the input: " << dir;
  EXPECT_TRUE(contains(r.out, dir.filename().string())) << "stdout names the folder: " << r.out;
  EXPECT_EQ(entries(dir), (std::set<std::string>{".bridgepound-results", "summary.json", "history.csv", "events.csv"}));
  EXPECT_TRUE(staging_left().empty());

  const auto j = nlohmann::json::parse(bptest::slurp(dir / "summary.json"));
  EXPECT_EQ(j["model"], "gap-spring");
  EXPECT_NEAR(j["duration_s"].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(j["motion"]["source"], "builtin:synthetic");
  for (const char* key : {"max_displacement_m", "min_displacement_m", "peak_abs_displacement_m", "peak_time_s"})
    EXPECT_TRUE(j["deck"].contains(key)) << key;
  EXPECT_TRUE(j.contains("closures"));
  EXPECT_TRUE(j["energy"].contains("balance_error_rel"));

  std::istringstream history(bptest::slurp(dir / "history.csv"));
  std::string header, row, last;
  std::getline(history, header);
  EXPECT_EQ(header.rfind("t_s,deck_x_m,deck_v_m_s,deck_energy_J", 0), 0u) << header;
  std::size_t rows = 0;
  while (std::getline(history, row))
    if (!row.empty()) {
      last = row;
      ++rows;
    }
  const double dt = j["integrator"]["dt_s"].get<double>();
  ASSERT_GT(dt, 0.0);
  EXPECT_GE(rows, static_cast<std::size_t>(std::llround(2.0 / dt)));
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), 2.0, 1e-9) << "the last row is at the end of the run";

  const std::string events = bptest::slurp(dir / "events.csv");
  EXPECT_EQ(events.rfind("t_s,side,kind", 0), 0u) << events.substr(0, 80);
}

TEST_F(Cli, RunningAgainCreatesASecondFolder) {
  const auto before = entries();
  ASSERT_EQ(run({"run", kExample, "--model", "1", "--duration", "2"}).status, 0);
  const auto first = new_folders(before);
  ASSERT_EQ(first.size(), 1u);
  const std::string summary = bptest::slurp(first[0] / "summary.json");
  const auto time = fs::last_write_time(first[0] / "summary.json");

  const auto middle = entries();
  const auto r = run({"run", kExample, "--model", "1", "--duration", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto second = new_folders(middle);
  ASSERT_EQ(second.size(), 1u) << "a second run writes a new folder";
  EXPECT_NE(second[0], first[0]);
  EXPECT_EQ(second[0].filename().string().rfind("two-span-overcrossing", 0), 0u) << second[0];
  EXPECT_TRUE(fs::exists(second[0] / "summary.json"));
  EXPECT_EQ(bptest::slurp(first[0] / "summary.json"), summary) << "the first folder is never overwritten";
  EXPECT_EQ(fs::last_write_time(first[0] / "summary.json"), time);
  EXPECT_TRUE(staging_left().empty());
}

TEST_F(Cli, OutToAnExistingFolderIsRefused) {
  fs::create_directory(work_ / "results");
  write(work_ / "results" / "notes.txt", "mine\n");
  const auto before = entries();
  const auto r = run({"run", kExample, "--model", "1", "--duration", "2", "--out", "results"});
  expect_rejected(r, before, {"--out", "results"});
  EXPECT_EQ(entries(work_ / "results"), std::set<std::string>{"notes.txt"});
  EXPECT_EQ(bptest::slurp(work_ / "results" / "notes.txt"), "mine\n");
}

TEST_F(Cli, OutToAnExistingFileIsRefused) {
  write(work_ / "results.txt", "mine\n");
  const auto before = entries();
  const auto r = run({"run", kExample, "--model", "1", "--duration", "2", "--out", "results.txt"});
  expect_rejected(r, before, {"--out", "results.txt"});
  EXPECT_EQ(bptest::slurp(work_ / "results.txt"), "mine\n");
}

TEST_F(Cli, OutIntoAMissingParentIsRefused) {
  const auto before = entries();
  const auto r = run({"run", kExample, "--model", "1", "--duration", "2", "--out", "no/such/dir"});
  expect_rejected(r, before, {"--out", "no/such/dir"});
}

TEST_F(Cli, OutToANewFolderWritesThere) {
  const auto r = run({"run", kExample, "--model", "1", "--duration", "2", "--out", "mine"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(entries(), std::set<std::string>{"mine"});
  EXPECT_EQ(entries(work_ / "mine"), (std::set<std::string>{".bridgepound-results", "summary.json", "history.csv", "events.csv"}));
}

TEST_F(Cli, RelativeRecordIsTakenFromTheBridgeFilesFolder) {
  fs::create_directory(work_ / "bridges");
  std::string record = "# time (s), acceleration (g)\n";
  for (int i = 0; i <= 100; ++i) record += std::to_string(i * 0.01) + " " + std::to_string(0.1 * std::sin(i * 0.3)) + "\n";
  write(work_ / "bridges" / "rec.txt", record);
  write(work_ / "bridges" / "b.toml",
        bptest::replace_once(kBridge, "source = \"builtin:quiet?duration=1&dt=0.01\"", "source = \"rec.txt\""));
  const auto r = run({"run", "bridges/b.toml", "--model", "1", "--out", "res"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(bptest::slurp(work_ / "res" / "summary.json"));
  EXPECT_EQ(fs::path(j["motion"]["source"].get<std::string>()), fs::path("bridges/rec.txt"));
  EXPECT_EQ(j["motion"]["points"], 101);
}

// ---------------------------------------------------------------------------------------
// Other commands

TEST_F(Cli, VersionExitsZero) {
  const auto r = run({"--version"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "bridgepound")) << r.out;
  EXPECT_TRUE(entries().empty());
}

TEST_F(Cli, HelpExitsZero) {
  const auto r = run({"run", "--help"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "--model")) << r.out;
}

TEST_F(Cli, NoCommandIsRejected) {
  const auto r = run({});
  EXPECT_EQ(r.status, 2) << r.err;
}

TEST_F(Cli, MotionSyntheticHasItsPoints) {
  const auto r = run({"motion", "builtin:synthetic"});
  ASSERT_EQ(r.status, 0) << r.err;
  // interface.md: dt 0.01 s, 20 s, so 20 / 0.01 + 1 samples.
  const std::string expected = std::to_string(std::lround(20.0 / 0.01) + 1);
  std::istringstream in(r.out);
  std::string line;
  bool found = false;
  while (std::getline(in, line)) {
    if (line.rfind("points:", 0) != 0) continue;
    found = true;
    std::istringstream fields(line.substr(7));
    std::string value;
    fields >> value;
    EXPECT_EQ(value, expected) << line;
  }
  EXPECT_TRUE(found) << r.out;
  EXPECT_TRUE(entries().empty());
}

TEST_F(Cli, MotionOfAMissingFileIsRejected) {
  const auto before = entries();
  expect_rejected(run({"motion", "nosuch.at2"}), before, {"nosuch.at2"});
}

}  // namespace

// ---------------------------------------------------------------------------------------
// What an engineer reads first, in SI and US units; no option or value silently idle.

namespace {

/// kBridge with the exact integrator (the default) and a short sine, so the gaps close.
std::string exact_bridge() {
  std::string b = bptest::replace_once(kBridge, "integrator = \"wilson-theta\"\ntheta = 1.4\n", "");
  return bptest::replace_once(b, "source = \"builtin:quiet?duration=1&dt=0.01\"",
                              "source = \"builtin:sine?amplitude=4&frequency=1.2&duration=4&dt=0.01\"");
}

}  // namespace

TEST_F(Cli, TheSummaryGivesTheBridgeAsReadThePeriodsAndThePeakForces) {
  input("b.toml", exact_bridge());
  const auto r = run({"run", "b.toml", "--model", "2", "--out", "res", "--no-history", "--set", "abutments.mass=1.5e5"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "exact integrator")) << r.out;
  EXPECT_TRUE(contains(r.out, "periods: deck on pier 0.8004 s")) << r.out;
  EXPECT_TRUE(contains(r.out, "largest impact: closing speed")) << r.out;
  const auto j = nlohmann::json::parse(bptest::slurp(work_ / "res" / "summary.json"));
  // The bridge as read: values in SI with where they came from.
  EXPECT_EQ(j["bridge"]["deck.mass"]["value"].get<double>(), 8e5);
  EXPECT_EQ(j["bridge"]["deck.mass"]["from"], "b.toml:" + std::to_string(line_of(exact_bridge(), "mass = 8.0e5")));
  EXPECT_EQ(j["bridge"]["abutments.right.mass"]["from"], "--set abutments.mass=1.5e5");
  EXPECT_EQ(j["bridge"]["abutments.right.tension_stiffness"]["from"], "default (= stiffness)");
  EXPECT_EQ(j["bridge"]["analysis.integrator"]["value"], "exact");
  EXPECT_EQ(j["bridge"]["analysis.integrator"]["from"], "default");
  // Periods and forces, checked against the bridge by hand.
  const double pi = 3.141592653589793;
  EXPECT_NEAR(j["periods_s"]["deck_on_pier"].get<double>(), 2 * pi * std::sqrt(8e5 / 4.93e7), 1e-12);
  EXPECT_NEAR(j["periods_s"]["right_abutment_on_soil"].get<double>(), 2 * pi * std::sqrt(1.5e5 / 1.5e8), 1e-12);
  EXPECT_NEAR(j["periods_s"]["deck_on_pier_and_right_abutment"].get<double>(),
              2 * pi * std::sqrt(8e5 / (4.93e7 + 1.5e8)), 1e-12);
  EXPECT_NEAR(j["periods_s"]["deck_on_pier_and_left_abutment"].get<double>(),
              2 * pi * std::sqrt(8e5 / (4.93e7 + 1.5e8)), 1e-12);
  EXPECT_NEAR(j["periods_s"]["deck_with_right_abutment"].get<double>(),
              2 * pi * std::sqrt((8e5 + 1.5e5) / (4.93e7 + 1.5e8)), 1e-12);
  const auto& p = j["peaks"];
  EXPECT_NEAR(p["pier_spring_N"].get<double>(), 4.93e7 * j["deck"]["peak_abs_displacement_m"].get<double>(), 1e-6);
  EXPECT_NEAR(p["right_abutment"]["spring_N"].get<double>(),
              1.5e8 * p["right_abutment"]["displacement_into_fill_m"].get<double>(), 1e-6);
  EXPECT_GT(p["max_impact_impulse_N_s"].get<double>(), 0.0);
  EXPECT_GT(p["right_abutment"]["displacement_into_fill_m"].get<double>(), 0.0);
}

TEST_F(Cli, UsUnitsPrintInchesAndKips) {
  input("b.toml", exact_bridge());
  const auto si = run({"run", "b.toml", "--model", "3", "--out", "si", "--no-history", "--set",
                       "abutments.equivalent_damping=2e6"});
  const auto us = run({"run", "b.toml", "--model", "3", "--out", "us", "--no-history", "--units", "us", "--set",
                       "abutments.equivalent_damping=2e6"});
  ASSERT_EQ(us.status, 0) << us.err;
  const auto j = nlohmann::json::parse(bptest::slurp(work_ / "us" / "summary.json"));
  const double peak_in = j["deck"]["peak_abs_displacement_m"].get<double>() / 0.0254;
  EXPECT_TRUE(contains(us.out, fmt::format("deck peak |x| = {:.4g} in", peak_in))) << us.out;
  EXPECT_TRUE(contains(us.out, fmt::format("{:.4g} kip*s/in", 2e6 / (4448.2216152605 / 0.0254)))) << us.out;
  EXPECT_TRUE(contains(us.out, "kip (spring)")) << us.out;
  EXPECT_TRUE(contains(si.out, " m at t =")) << si.out;
  EXPECT_EQ(bptest::slurp(work_ / "us" / "summary.json"), bptest::slurp(work_ / "si" / "summary.json"))
      << "summary.json stays SI";
  const auto bad = run({"run", "b.toml", "--model", "1", "--out", "x", "--units", "imperial"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(contains(bad.err, "--units")) << bad.err;
}

TEST_F(Cli, OptionsACommandDoesNotReadAreRefused) {
  input("b.toml", exact_bridge());
  const auto before = entries();
  expect_rejected(run({"verify", "b.toml", "--integrator", "wilson-theta"}), before, {"--integrator", "every integrator"});
  expect_rejected(run({"calibrate", "b.toml", "--no-history"}), before, {"--no-history"});
  expect_rejected(run({"sweep", "s.toml", "--resume"}), before, {"s.toml"});
}

TEST_F(Cli, AParameterOfAnotherIntegratorIsWarnedOnStderrAndInTheSummary) {
  input("b.toml", exact_bridge());
  const auto r = run({"run", "b.toml", "--model", "1", "--out", "res", "--no-history", "--theta", "1.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "bridgepound: warning: --theta 1.5: analysis.theta = 1.5 has no effect")) << r.err;
  const auto j = nlohmann::json::parse(bptest::slurp(work_ / "res" / "summary.json"));
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_TRUE(contains(j["warnings"][0].get<std::string>(), "has no effect"));
}

TEST_F(Cli, Model3WithoutADamperIsRefusedNamingTheKey) {
  input("b.toml", exact_bridge());
  const auto before = entries();
  expect_rejected(run({"run", "b.toml", "--model", "3", "--out", "res"}), before,
                  {"abutments.left.equivalent_damping", "equivalent_damping = 0"});
  EXPECT_EQ(run({"run", "b.toml", "--model", "3", "--out", "res", "--set", "abutments.equivalent_damping=0"}).status, 0);
}

TEST_F(Cli, ResumeWithNothingToResumeSaysSo) {
  input("b.toml", exact_bridge());
  input("s.toml", "bridge = \"b.toml\"\nmodels = [1]\n");
  const auto before = entries();
  expect_rejected(run({"sweep", "s.toml", "--out", "sw", "--resume"}), before, {"--resume", "nothing to resume"});
}

TEST_F(Cli, AMissingRecordNamesThePathItResolvedTo) {
  input("b.toml", exact_bridge());
  const auto before = entries();
  expect_rejected(run({"run", "b.toml", "--model", "1", "--motion", "records/none.at2"}), before,
                  {"no such file: " + (work_ / "records/none.at2").string()});
}

namespace {

TEST_F(Cli, MotionSpectrumWritesItsTableAndFigureAndRefusesWhatItCannotUse) {
  const std::string sine = "builtin:sine?amplitude=2&frequency=1&duration=10&dt=0.01";
  auto r = run({"motion", sine, "--spectrum", "--damping", "0.05", "--out", "sp"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("response spectrum, damping ratio 0.05"), std::string::npos) << r.out;
  const std::string csv = bptest::slurp(work_ / "sp" / "spectrum.csv");
  EXPECT_EQ(csv.rfind("period_s,sa_g,psa_m_s2,psv_m_s,sd_m,peak_time_s\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 121);
  EXPECT_TRUE(fs::exists(work_ / "sp" / "spectrum.gp"));
  // The default folder is named after the record; a second run never writes over it.
  r = run({"motion", sine, "--spectrum"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(work_ / "builtin-sine-spectrum" / "spectrum.csv"));
  EXPECT_EQ(run({"motion", sine, "--spectrum", "--out", "sp"}).status, 2) << "an existing folder without --force";
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"motion", sine, "--damping", "0.05"},
                                              {"motion", sine, "--out", "x"},
                                              {"motion", "--spectrum"},
                                              {"motion", sine, "--spectrum", "--damping", "1.5", "--out", "y"}}) {
    r = run(bad);
    EXPECT_EQ(r.status, 2) << bad[1] << " " << (bad.size() > 2 ? bad[2] : "") << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(work_ / "x"));
  EXPECT_FALSE(fs::exists(work_ / "y"));
}

}  // namespace

namespace {

TEST_F(Cli, FragilityFitsAStripesFileAndRefusesOneWithoutAFit) {
  input("stripes.csv", "intensity,count,failures\n0.1,20,0\n0.2,20,1\n0.3,20,4\n0.4,20,9\n0.5,20,12\n0.6,20,15\n"
                       "0.8,20,19\n1.0,20,20\n");
  auto r = run({"fragility", "stripes.csv", "--out", "fit"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("theta = 0.427662"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(bptest::slurp(work_ / "fit" / "fragility.json"));
  EXPECT_NEAR(j["theta"].get<double>(), 0.4276618, 1e-6);
  EXPECT_EQ(j["median"].get<double>(), j["theta"].get<double>());
  EXPECT_NEAR(j["beta"].get<double>(), 0.4171590, 1e-6);
  // The intervals: ln theta +- 1.96 se about ln theta, beta +- 1.96 se.
  const double m = j["median"].get<double>(), se = j["se_ln_theta"].get<double>();
  EXPECT_NEAR(std::log(j["median_ci95"][1].get<double>() / m), 1.959964 * se, 1e-6 * se);
  EXPECT_NEAR(std::log(m / j["median_ci95"][0].get<double>()), 1.959964 * se, 1e-6 * se);
  EXPECT_NEAR(j["beta_ci95"][1].get<double>() - j["beta"].get<double>(), 1.959964 * j["se_beta"].get<double>(), 1e-9);
  EXPECT_EQ(j["stripes"].size(), 8u);
  EXPECT_TRUE(fs::exists(work_ / "fit" / "fragility.csv"));
  input("separated.csv", "0.1,10,0\n0.2,10,0\n0.5,10,10\n");
  r = run({"fragility", "separated.csv", "--out", "sep"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("separated.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("beta -> 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(work_ / "sep"));
  input("broken.csv", "0.1,10,0\n0.2,ten,3\n");
  r = run({"fragility", "broken.csv"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("broken.csv:2"), std::string::npos) << r.err;
}

}  // namespace

namespace {

TEST_F(Cli, ASweepOverASuiteWritesItsStatistics) {
  // Three records scaled to two PGAs: results.csv holds every case, statistics.csv each
  // point's spread across the three, and statistics.png draws the median with its band.
  write(work_ / "bridge.toml", bptest::replace_once(kBridge, "builtin:quiet?duration=1&dt=0.01", "builtin:synthetic"));
  write(work_ / "three.suite", "builtin:synthetic\nbuiltin:synthetic?seed=7\nbuiltin:synthetic?seed=11\n");
  write(work_ / "s.toml", R"(bridge = "bridge.toml"
models = [1, 2]
motions = ["three.suite"]
duration = 3.0
[intensity]
measure = "pga"
value = ["0.2 g", "0.4 g"]
)");
  auto r = run({"sweep", "s.toml", "--out", "out"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("across its 3 records"), std::string::npos) << r.out;
  EXPECT_EQ(bptest::lines(work_ / "out" / "results.csv"), 1 + 3 * 2 * 2);
  const std::string st = bptest::slurp(work_ / "out" / "statistics.csv");
  EXPECT_EQ(st.substr(0, st.find('\n')), "model,pga_g,output,records,median,log_std,p16,p84");
  EXPECT_NE(st.find("\ngap-spring,0.4,peak_abs_displacement_m,3,"), std::string::npos) << st;
  EXPECT_TRUE(fs::exists(work_ / "out" / "statistics.gp"));
  // A suite's own factors and [intensity] cannot both hold.
  write(work_ / "scaled.suite", "builtin:synthetic 2\n");
  write(work_ / "bad.toml", "bridge = \"bridge.toml\"\nmodels = [1]\nmotions = [\"scaled.suite\"]\n[intensity]\n"
                            "measure = \"pga\"\nvalue = \"0.2 g\"\n");
  r = run({"sweep", "bad.toml", "--out", "bad"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not both"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(work_ / "bad"));
}

TEST_F(Cli, SensitivityWritesItsIndicesAndRefusesWhatItCannotGive) {
  write(work_ / "bridge.toml", bptest::replace_once(kBridge, "builtin:quiet?duration=1&dt=0.01", "builtin:synthetic"));
  write(work_ / "s.toml", R"(bridge = "bridge.toml"
models = [1, 2]
duration = 3.0
[vary]
"abutments.gap" = { linear = ["0.5 in", "2 in"], points = 2 }
"abutments.restitution" = [0.4, 0.8]
)");
  auto r = run({"sensitivity", "s.toml", "--samples", "64", "--output", "impact_effect", "--out", "sens"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("512 analyses (N = 64, 2 factors)"), std::string::npos) << r.out;
  const std::string csv = bptest::slurp(work_ / "sens" / "sensitivity.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "parameter,first_order,total,first_order_low,first_order_high,total_low,total_high");
  EXPECT_EQ(bptest::lines(work_ / "sens" / "sensitivity.csv"), 3);
  EXPECT_NE(csv.find("\nabutments.restitution,"), std::string::npos);
  const auto j = nlohmann::json::parse(bptest::slurp(work_ / "sens" / "sensitivity.json"));
  EXPECT_EQ(j["analyses"].get<int>(), 512);
  EXPECT_TRUE(fs::exists(work_ / "sens" / "samples.csv"));
  // Several models and no --model; an output results.csv has not; a model the study lacks.
  r = run({"sensitivity", "s.toml", "--samples", "8", "--out", "x"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--model"), std::string::npos) << r.err;
  r = run({"sensitivity", "s.toml", "--samples", "8", "--model", "2", "--output", "peak_speed", "--out", "y"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;
  r = run({"sensitivity", "s.toml", "--samples", "8", "--model", "3", "--out", "z"});
  EXPECT_EQ(r.status, 2);
  for (const char* d : {"x", "y", "z"}) EXPECT_FALSE(fs::exists(work_ / d)) << d;
}

TEST_F(Cli, FragilityOfAnIdaStudyFitsEachModelAndLimitState) {
  write(work_ / "bridge.toml", bptest::replace_once(kBridge, "builtin:quiet?duration=1&dt=0.01", "builtin:synthetic"));
  write(work_ / "ida.toml", R"(bridge = "bridge.toml"
models = [1, 2]
motions = ["builtin:synthetic", "builtin:synthetic?seed=2", "builtin:synthetic?seed=3", "builtin:synthetic?seed=4"]
duration = 4.0
[intensity]
measure = "pga"
value = { linear = ["0.05 g", "1 g"], points = 6 }
)");
  auto r = run({"fragility", "ida.toml", "--seat-width", "2 in", "--out", "f"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("over 6 stripes of PGA (g)"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(bptest::slurp(work_ / "f" / "fragility.json"));
  ASSERT_EQ(j["curves"].size(), 4u) << "contact and unseating for models 1 and 2";
  EXPECT_EQ(j["curves"][1]["limit_state"], "unseating");
  EXPECT_EQ(j["curves"][1]["stripes"].size(), 6u);
  EXPECT_EQ(j["seat_width_left_m"].get<double>(), 0.0508);
  EXPECT_EQ(bptest::lines(work_ / "f" / "results.csv"), 1 + 4 * 6 * 2);
  // The same from the sweep's results.csv.
  ASSERT_EQ(run({"sweep", "ida.toml", "--out", "s"}).status, 0);
  r = run({"fragility", "s/results.csv", "--seat-width", "2 in", "--out", "g"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(bptest::slurp(work_ / "g" / "stripes.csv"), bptest::slurp(work_ / "f" / "stripes.csv"));
  r = run({"fragility", "s/results.csv", "--jobs", "2", "--out", "h"});
  EXPECT_EQ(r.status, 2) << "--jobs runs nothing on a results.csv";
  EXPECT_NE(r.err.find("--jobs"), std::string::npos) << r.err;
  // An existing results folder is refused before the study runs.
  r = run({"fragility", "ida.toml", "--out", "f"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  // A yielding backfill in the bridge: its curve too (model 1's fitted or said why; model 2's said why).
  write(work_ / "fill.toml", bptest::slurp(work_ / "ida.toml") +
                                 "[set]\n\"abutments.backfill\" = \"elastoplastic\"\n"
                                 "\"abutments.passive_capacity\" = \"300 kip\"\n");
  r = run({"fragility", "fill.toml", "--out", "fill"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto jf = nlohmann::json::parse(bptest::slurp(work_ / "fill" / "fragility.json"));
  ASSERT_EQ(jf["curves"].size(), 4u) << "contact and backfill for models 1 and 2 (no seat width)";
  EXPECT_EQ(jf["curves"][1]["limit_state"], "backfill");
  EXPECT_NEAR(jf["backfill_capacity_right_at_m"].get<double>(), 0.025 + 300 * 4448.2216152605 / 1.5e8, 1e-12);
  EXPECT_TRUE(jf["curves"][3].contains("no_fit"));
  // A study that varies a key, or has one stripe; an IDA option given a stripes file.
  write(work_ / "vary.toml", bptest::slurp(work_ / "ida.toml") + "[vary]\n\"abutments.gap\" = [0.01, 0.02]\n");
  r = run({"fragility", "vary.toml", "--out", "v"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("intensity only"), std::string::npos) << r.err;
  // Under mpirun each rank would run the whole study: refused, saying how to share it.
  setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
  setenv("OMPI_COMM_WORLD_RANK", "0", 1);
  r = run({"fragility", "ida.toml", "--out", "ranks"});
  unsetenv("OMPI_COMM_WORLD_SIZE");
  unsetenv("OMPI_COMM_WORLD_RANK");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("sweep STUDY.toml"), std::string::npos) << r.err;
  input("stripes.csv", "0.1,10,1\n0.2,10,5\n0.4,10,9\n");
  r = run({"fragility", "stripes.csv", "--seat-width", "2 in", "--out", "w"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--seat-width"), std::string::npos) << r.err;
}

TEST_F(Cli, MotionSpectraOfASuiteGiveTheirMedian) {
  auto r = run({"motion", "builtin:synthetic", "builtin:synthetic?seed=7", "builtin:synthetic?seed=11", "--spectrum",
                "--out", "suite"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("3 records: response spectra"), std::string::npos) << r.out;
  std::istringstream all(bptest::slurp(work_ / "suite" / "spectra.csv")), med(bptest::slurp(work_ / "suite" / "spectrum.csv"));
  std::string line;
  std::getline(all, line);
  EXPECT_EQ(line, "record,period_s,sa_g,psa_m_s2,psv_m_s,sd_m,peak_time_s");
  std::vector<std::vector<double>> sa(3);  // per record, per period
  for (int rec = 0; rec < 3; ++rec)
    for (int i = 0; i < 120 && std::getline(all, line); ++i) {
      const auto c1 = line.find(','), c2 = line.find(',', c1 + 1), c3 = line.find(',', c2 + 1);
      sa[rec].push_back(std::stod(line.substr(c2 + 1, c3 - c2 - 1)));
    }
  std::getline(med, line);
  EXPECT_EQ(line, "period_s,records,median_sa_g,p16_sa_g,p84_sa_g,log_std_sa");
  for (int i = 0; i < 120; ++i) {
    ASSERT_TRUE(std::getline(med, line));
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
    std::vector<double> three = {sa[0][i], sa[1][i], sa[2][i]};
    std::sort(three.begin(), three.end());
    EXPECT_EQ(v[1], 3.0);
    EXPECT_DOUBLE_EQ(v[2], three[1]) << "period " << v[0];
  }
  EXPECT_EQ(run({"motion", "builtin:synthetic", "builtin:quiet"}).status, 2) << "two records without --spectrum";
  r = run({"motion", ".", "--spectrum", "--out", "none"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("*.at2"), std::string::npos) << r.err;
}

}  // namespace

namespace {

TEST_F(Cli, HysteresisPushesAnElementThroughCyclesAndRefusesWhatItCannotRead) {
  input("frames.toml", bptest::slurp(std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-frame-bridge.toml"));
  auto r = run({"hysteresis", "frames.toml", "--element", "hinge_restrainer", "--amplitudes", "1 in, 3 in", "--unit",
                "in", "--out", "h"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("hinge_restrainer of frames.toml: 401 path points"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(bptest::slurp(work_ / "h" / "hysteresis.json"));
  // Yielding from 0.5 + 2.108 in to 3 in at 234 kip: F_y (3 in - 2.608 in) dissipated.
  const double fy = 234.0 * 4448.2216152605, k = 111.0 * 4448.2216152605 / 0.0254;
  EXPECT_NEAR(j["dissipated_J"].get<double>(), fy * (3.0 * 0.0254 - 0.5 * 0.0254 - fy / k), 1e-6);
  EXPECT_NEAR(j["max_force_N"].get<double>(), fy, 1e-6);
  const std::string csv = bptest::slurp(work_ / "h" / "hysteresis.csv");
  EXPECT_EQ(csv.rfind("u_m,force_N,path_index,event\n", 0), 0u);
  EXPECT_NE(csv.find(",yield\n"), std::string::npos);
  input("path.txt", "0\n1 in, 2 in  # a comment\n0.01\n-25 mm\n");
  r = run({"hysteresis", "frames.toml", "--element", "abutment_left", "--path", "path.txt", "--out", "p"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("5 path points"), std::string::npos) << r.out;
  input("bad.txt", "0\n1 in\n2 kip\n");
  std::string thirty = "1";  // (30 cycles of 4 x 10,000 points: past 10^6)
  for (int i = 1; i < 30; ++i) thirty += ", 1";
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"hysteresis", "frames.toml", "--element", "nope", "--amplitudes", "1 in", "--out", "x"},
        {"hysteresis", "frames.toml", "--element", "hinge", "--out", "x"},
        {"hysteresis", "frames.toml", "--element", "hinge", "--amplitudes", "1", "--path", "path.txt", "--out", "x"},
        {"hysteresis", "frames.toml", "--element", "hinge", "--path", "bad.txt", "--out", "x"},
        {"hysteresis", "frames.toml", "--element", "hinge", "--path", "path.txt", "--points", "9", "--out", "x"},
        {"hysteresis", "frames.toml", "--element", "hinge", "--path", "path.txt", "--points", "50", "--out", "x"},
        {"hysteresis", "frames.toml", "--element", "hinge", "--amplitudes", "1, 2, 3", "--points", "100000", "--out", "x"},
        {"hysteresis", "frames.toml", "--element", "hinge", "--amplitudes", thirty, "--points", "10000", "--out", "x"},
        {"hysteresis", "frames.toml", "--element", "hinge", "--amplitudes", "-1 in", "--out", "x"},
        {"hysteresis", "frames.toml", "--element", "hinge", "--amplitudes", "1", "--unit", "kip", "--out", "x"}}) {
    r = run(bad);
    EXPECT_EQ(r.status, 2) << bad[3] << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
  }
  EXPECT_NE(run({"hysteresis", "frames.toml", "--element", "hinge", "--path", "bad.txt", "--out", "x"}).err.find("bad.txt:3"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(work_ / "x"));
}

}  // namespace
