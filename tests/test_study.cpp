// Studies: reading study files, the order of cases, and results independent of --jobs.

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "bridgepound/contact/analysis.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/run/run.hpp"
#include "bridgepound/study/study.hpp"
#include "support.hpp"

namespace {

namespace bp = bridgepound;
namespace fs = std::filesystem;

const std::string kExampleDir = std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples";

bp::study::StudySpec study(const std::string& text) {
  return bp::study::parse_study(text, "s.toml", kExampleDir);
}

TEST(Study, RangesListsAndOrder) {
  const auto s = study(R"(
bridge = "two-span-overcrossing.toml"
models = [1, "classical-impact"]
motions = ["builtin:synthetic", "builtin:sine?amplitude=2&frequency=1&duration=5&dt=0.01"]
[vary]
"abutments.stiffness" = { log = [1e7, 1e9], points = 3 }
abutments.gap = ["25 mm", 0.05]
)");
  ASSERT_EQ(s.vary.size(), 2u);
  EXPECT_EQ(s.vary[0].key, "abutments.stiffness");
  ASSERT_EQ(s.vary[0].values.size(), 3u);
  EXPECT_DOUBLE_EQ(std::stod(s.vary[0].values[1]), 1e8);
  EXPECT_EQ(s.vary[1].key, "abutments.gap");
  EXPECT_EQ(s.vary[1].values[0], "'25 mm'");  // TOML text, applied as abutments.gap = '25 mm'
  const auto c = bp::study::cases(s);
  ASSERT_EQ(c.size(), 2u * 3u * 2u * 2u);
  // Motions outermost, then the parameters in file order (first slowest), then models.
  EXPECT_EQ(c[0].motion, 0u);
  EXPECT_EQ(c[1].model, bp::model::ModelKind::kClassicalImpact);
  EXPECT_EQ(c[2].values, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(c[4].values, (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(c[12].motion, 1u);
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(c[i].index, i);
}

void expect_error(const std::string& text, const std::string& key, long line) {
  try {
    (void)study(text);
    FAIL() << "accepted: " << text;
  } catch (const bp::InputError& e) {
    EXPECT_EQ(e.info().key, key) << e.what();
    EXPECT_EQ(e.info().line, line) << e.what();
    EXPECT_EQ(e.info().file, "s.toml");
  }
}

TEST(Study, BadStudyFilesNameFileLineAndKey) {
  expect_error("bridge = \"b.toml\"\nmodels = [1]\ncolour = 3\n", "colour", 3);
  expect_error("bridge = \"b.toml\"\nmodels = [4]\n", "models", 2);
  expect_error("bridge = \"b.toml\"\nmodels = []\n", "models", 2);
  expect_error("bridge = \"b.toml\"\nmodels = [1]\n[vary]\n\"abutments.gap\" = { log = [0, 1], points = 3 }\n",
               "vary.abutments.gap", 4);
  expect_error("bridge = \"b.toml\"\nmodels = [1]\n[vary]\n\"abutments.gap\" = { linear = [0, 1], points = 1 }\n",
               "vary.abutments.gap.points", 4);
  expect_error("bridge = \"b.toml\"\nmodels = [1]\n[vary]\n\"abutments.gap\" = 3\n", "vary.abutments.gap", 4);
  expect_error("bridge = \"b.toml\"\nmodels = [1]\ncalibrate = true\n", "calibrate", 3);
  expect_error("bridge = \"b.toml\"\nmodels = [1]\nduration = \"3 kg\"\n", "duration", 3);
}

TEST(Study, ABadVariedValueIsCaughtBeforeAnythingRuns) {
  const auto s = study(R"(
bridge = "two-span-overcrossing.toml"
models = [1]
[vary]
"abutments.restitution" = [0.5, 1.5]
)");
  try {
    (void)bp::study::run_study(s, {});
    FAIL();
  } catch (const bp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("[vary] abutments.restitution = 1.5"), std::string::npos) << e.what();
    EXPECT_EQ(e.info().key, "abutments.restitution");
  }
}

TEST(Study, ResultsAreTheSameForAnyNumberOfJobs) {
  const auto s = study(R"(
bridge = "two-span-overcrossing.toml"
models = [1, 2, 3]
duration = 5.0
[vary]
"abutments.stiffness" = { log = [3e7, 3e8], points = 4 }
"abutments.restitution" = [0.4, 0.8]
"abutments.equivalent_damping" = [1e6]
)");
  bp::study::Options one, two, many;
  one.jobs = 1;
  two.jobs = 2;
  many.jobs = 7;
  const std::string a = bp::study::run_study(s, one);
  EXPECT_EQ(a, bp::study::run_study(s, two));
  EXPECT_EQ(a, bp::study::run_study(s, many));
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 1 + 4 * 2 * 3);
  EXPECT_EQ(a.substr(0, a.find('\n')),
            "case,motion,model,abutments.stiffness,abutments.restitution,abutments.equivalent_damping,"
            "peak_abs_displacement_m,max_displacement_m,min_displacement_m,peak_time_s,closures_left,"
            "closures_right,impacts_left,impacts_right,input_J,impact_dissipated_J,deck_impact_loss_J,"
            "equivalent_damper_J,damping_J,balance_error_rel");
}

TEST(Study, ARowEqualsTheSingleRun) {
  const auto s = study(R"(
bridge = "two-span-overcrossing.toml"
models = [2]
duration = 5.0
[vary]
"abutments.stiffness" = [4e8]
)");
  const std::string csv = bp::study::run_study(s, {});
  auto b = bptest::example_bridge();
  b.left.stiffness_N_per_m = b.right.stiffness_N_per_m = 4e8;
  b.left.tension_stiffness_N_per_m = b.right.tension_stiffness_N_per_m = 4e8;
  b.analysis.dt_s = 0.005;
  b.motion.source = "builtin:synthetic";
  b.motion_duration_s = 5.0;
  const auto a = bp::run::analyze(b, bp::model::ModelKind::kClassicalImpact, false);
  const std::string row = csv.substr(csv.find('\n') + 1);
  EXPECT_NE(row.find("," + fmt::format("{}", a.result.deck_peak_abs_x_m) + ","), std::string::npos) << row;
}

TEST(Study, EachColumnIsTheResultItNames) {
  // A bridge whose sides differ (the left gap twice the right), so that no two columns of
  // results.csv could be swapped unseen: each column against the single run's field.
  const auto s = study(R"(
bridge = "two-span-overcrossing.toml"
models = [1, 2]
duration = 10.0
[set]
"abutments.left.gap" = 0.05
"abutments.right.gap" = 0.01
)");
  const std::string csv = bp::study::run_study(s, {});
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), 3u);
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < rows[0].size(); ++i)
      if (rows[0][i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  for (int row = 1; row <= 2; ++row) {
    auto b = bptest::example_bridge();
    b.left.gap_m = 0.05, b.right.gap_m = 0.01;
    b.analysis.dt_s = 0.005;
    b.motion.source = "builtin:synthetic";
    b.motion_duration_s = 10.0;
    const auto kind = row == 1 ? bp::model::ModelKind::kGapSpring : bp::model::ModelKind::kClassicalImpact;
    const auto r = bp::run::analyze(b, kind, false).result;
    const auto& cells = rows[static_cast<std::size_t>(row)];
    auto expect = [&](const std::string& name, auto value) {
      EXPECT_EQ(cells[column(name)], fmt::format("{}", value)) << name << ", model " << row;
    };
    EXPECT_NE(r.closures_left + r.impacts_left, r.closures_right + r.impacts_right) << "the sides must differ";
    expect("peak_abs_displacement_m", r.deck_peak_abs_x_m);
    expect("max_displacement_m", r.deck_max_x_m);
    expect("min_displacement_m", r.deck_min_x_m);
    expect("peak_time_s", r.deck_peak_time_s);
    expect("closures_left", r.closures_left);
    expect("closures_right", r.closures_right);
    expect("impacts_left", r.impacts_left);
    expect("impacts_right", r.impacts_right);
    expect("input_J", r.energy.input_J);
    expect("impact_dissipated_J", r.energy.impact_dissipated_J);
    expect("deck_impact_loss_J", r.energy.deck_impact_loss_J);
    expect("equivalent_damper_J", r.energy.equivalent_damper_J);
    expect("damping_J", r.energy.damping_J);
    expect("balance_error_rel", r.balance_error_rel);
  }
}

// ---- Fuzzing findings (fuzz/README.md) ---------------------------------------------------

// Finding S1: a linear range whose ends are 3.4e308 apart gave nan values, a log range
// whose ratio overflows gave inf.
TEST(FuzzRegression, RangesWhoseArithmeticOverflowsAreRefused) {
  expect_error("bridge = \"b.toml\"\nmodels = [1]\n[vary]\n\"abutments.gap\" = { linear = [-1.7e308, 1.7e308], points = 3 }\n",
               "vary.abutments.gap", 4);
  expect_error("bridge = \"b.toml\"\nmodels = [1]\n[vary]\n\"abutments.gap\" = { log = [1e-300, 1e300], points = 3 }\n",
               "vary.abutments.gap", 4);
  const auto s = study("bridge = \"b.toml\"\nmodels = [1]\n[vary]\n\"abutments.gap\" = { linear = [-1e307, 1e307], points = 3 }\n");
  ASSERT_EQ(s.vary.at(0).values.size(), 3u);
  EXPECT_EQ(std::stod(s.vary[0].values[1]), 0.0);
}

// Finding S2: a study of 1e10 cases was accepted, and sweep ran out of memory listing them.
TEST(FuzzRegression, AStudyOfTooManyCasesIsRefused) {
  expect_error("bridge = \"b.toml\"\nmodels = [1]\n[vary]\n"
               "\"abutments.gap\" = { linear = [0, 1], points = 100000 }\n"
               "\"abutments.stiffness\" = { log = [1e7, 1e9], points = 100000 }\n",
               "vary", 3);
  const auto s = study("bridge = \"b.toml\"\nmodels = [1, 2]\n[vary]\n"
                       "\"abutments.gap\" = { linear = [0, 1], points = 1000 }\n"
                       "\"abutments.stiffness\" = { log = [1e7, 1e9], points = 500 }\n");
  ASSERT_EQ(s.vary.size(), 2u);  // 2 x 1000 x 500: the most cases a study may have
  EXPECT_EQ(s.models.size() * s.vary[0].values.size() * s.vary[1].values.size(), 1000000u);
}

// Finding S3: a key varied twice ("a.b" and [vary.a] b) or both set and varied: only the
// last override counted, and results.csv showed values that were not run.
TEST(FuzzRegression, AKeyVariedTwiceOrSetAndVariedIsRefused) {
  expect_error("bridge = \"b.toml\"\nmodels = [1]\n[vary]\n\"abutments.gap\" = [0.01, 0.02]\n"
               "abutments.gap = [0.03]\n",
               "vary.abutments.gap", 5);
  expect_error("bridge = \"b.toml\"\nmodels = [1]\n[vary]\n\"analysis.dt\" = [0.01, 0.02]\n"
               "[set]\n\"analysis.dt\" = 0.005\n",
               "set.analysis.dt", 6);
}

}  // namespace

namespace {

/// A folder with the example bridge file rewritten to give each side its own gap.
struct PerSideGaps {
  fs::path dir = fs::temp_directory_path() / fmt::format("bridgepound-study-sides-{}", ::getpid());
  PerSideGaps() {
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::string text = bptest::slurp(kExampleDir + "/two-span-overcrossing.toml");
    text = bptest::replace_once(text, "gap = 0.025 ", "# gap = 0.025 ");
    text += "\n[abutments.left]\ngap = 0.01\n\n[abutments.right]\ngap = 0.04\n";
    std::ofstream(dir / "bridge.toml") << text;
  }
  ~PerSideGaps() { fs::remove_all(dir); }
  bp::study::StudySpec study(const std::string& text) const {
    return bp::study::parse_study("bridge = \"bridge.toml\"\n" + text, "s.toml", dir.string());
  }
};

/// The peak deck displacements of a study's rows, in case order.
std::vector<std::string> column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::istringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  const auto at = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string f;
    for (long i = 0; std::getline(r, f, ','); ++i)
      if (i == at) out.push_back(f);
  }
  return out;
}

}  // namespace

TEST(Study, AVariedKeyThatTheFileGivesPerSideSetsEverySide) {
  const PerSideGaps b;
  const auto s = b.study("models = [1]\nduration = 5.0\n[vary]\n\"abutments.gap\" = [0.002, 0.2]\n");
  const std::string csv = bp::study::run_study(s, {});
  const auto peaks = column(csv, "peak_abs_displacement_m");
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NE(peaks[0], peaks[1]) << "the varied gap changes the results:\n" << csv;
  // Row 2 equals a run with both gaps 0.2 m.
  auto spec = bp::io::load_bridge_file((b.dir / "bridge.toml").string(),
                                       bp::io::set_overrides({"abutments.left.gap=0.2", "abutments.right.gap=0.2",
                                                              "motion.duration=5.0"}));
  const auto a = bp::run::analyze(spec, bp::model::ModelKind::kGapSpring, false);
  EXPECT_EQ(peaks[1], fmt::format("{}", a.result.deck_peak_abs_x_m));
}

TEST(Study, TogetherGroupsAdvanceTheirKeysInStep) {
  const PerSideGaps b;
  const auto s = b.study(R"(models = [1]
duration = 5.0
[vary]
"abutments.stiffness" = [1e8, 2e8]
[[together]]
"abutments.left.gap" = { linear = ["0.5 in", "1.5 in"], points = 3 }
"abutments.right.gap" = ["40 mm", "30 mm", "20 mm"]
)");
  ASSERT_EQ(s.vary.size(), 3u);
  EXPECT_EQ(s.vary[1].dimension, s.vary[2].dimension);
  EXPECT_NE(s.vary[0].dimension, s.vary[1].dimension);
  EXPECT_EQ(s.vary[1].values[1], "'1 in'") << "a range with a unit keeps it";
  const auto c = bp::study::cases(s);
  ASSERT_EQ(c.size(), 2u * 3u) << "a group is one dimension";
  EXPECT_EQ(c[1].values, (std::vector<std::size_t>{0, 1, 1}));
  EXPECT_EQ(c[5].values, (std::vector<std::size_t>{1, 2, 2}));
  const std::string csv = bp::study::run_study(s, {});
  EXPECT_EQ(column(csv, "abutments.left.gap")[1], "1 in");
  EXPECT_EQ(column(csv, "abutments.right.gap")[1], "30 mm");
}

TEST(Study, RangesWithUnitsAreCheckedAgainstTheKey) {
  // Ends with units keep their unit, so the bridge file checks the dimension.
  const auto s = study(R"(
bridge = "two-span-overcrossing.toml"
models = [1]
[vary]
"abutments.gap" = { linear = ["1 kg", "2 kg"], points = 2 }
)");
  EXPECT_THROW(bp::study::run_study(s, {}), bp::InputError);
  // Mixed units are converted: the values in SI base units.
  const auto m = study(R"(
bridge = "two-span-overcrossing.toml"
models = [1]
[vary]
"abutments.gap" = { linear = ["0 in", "50.8 mm"], points = 3 }
)");
  EXPECT_EQ(m.vary[0].values[1], "'0.0254 m'");
  expect_error("bridge = \"x.toml\"\nmodels = [1]\n[vary]\n\"abutments.gap\" = { linear = [\"0 in\", 0.05], points = 3 }\n",
               "vary.abutments.gap", 4);
  expect_error("bridge = \"x.toml\"\nmodels = [1]\n[[together]]\n\"abutments.gap\" = [1, 2]\n\"abutments.mass\" = [1]\n",
               "together.abutments.mass", 5);
  expect_error("bridge = \"x.toml\"\nmodels = [1]\n[[together]]\n\"abutments.gap\" = [1, 2]\n", "together", 3);
}

namespace {

TEST(Study, AContactLawIsAStudyParameterOfModel2) {
  // [vary] contact: the classical row is model 2's own, the hertzdamp row the analysis that
  // `run --contact hertzdamp` makes of the same bridge; the column holds the law.
  const auto s = study(R"(
bridge = "two-span-overcrossing.toml"
models = [2]
duration = 4.0
[vary]
contact = ["classical", "hertzdamp"]
)");
  const std::string csv = bp::study::run_study(s, {});
  EXPECT_NE(csv.find("case,motion,model,contact,"), std::string::npos) << csv.substr(0, 80);
  auto b = bptest::example_bridge();
  b.analysis.dt_s = 0.005;
  b.motion.source = "builtin:synthetic";
  b.motion_duration_s = 4.0;
  const auto classical = bp::run::analyze(b, bp::model::ModelKind::kClassicalImpact, false);
  b.left.hertz_stiffness_N_per_m1_5 = b.right.hertz_stiffness_N_per_m1_5 = 25000.0 * 4448.2216152605 / std::pow(0.0254, 1.5);
  const auto hd = bp::contact::analyze_contact(b, bp::contact::ContactLaw::kHertzdamp, bp::run::read_record(b), false);
  std::istringstream in(csv);
  std::string header, row0, row1;
  std::getline(in, header), std::getline(in, row0), std::getline(in, row1);
  EXPECT_NE(row0.find(",classical," + fmt::format("{},", classical.result.deck_peak_abs_x_m)), std::string::npos) << row0;
  EXPECT_NE(row1.find(",hertzdamp," + fmt::format("{},", hd.base.result.deck_peak_abs_x_m)), std::string::npos) << row1;
  EXPECT_NE(hd.base.result.deck_peak_abs_x_m, classical.result.deck_peak_abs_x_m);
  // What cannot be: a law that is none, a study without model 2, a calibration against a
  // contact law, a law whose stiffness the bridge lacks.
  auto error = [](const std::string& body) {
    try {
      (void)bp::study::run_study(study("bridge = \"two-span-overcrossing.toml\"\n" + body), {});
    } catch (const bp::InputError& e) {
      return e.info().key + ": " + e.info().expected;
    }
    return std::string("no error");
  };
  EXPECT_NE(error("models = [2]\n[set]\ncontact = \"rubber\"\n").find("set.contact"), std::string::npos);
  EXPECT_NE(error("models = [1]\n[vary]\ncontact = [\"hertz\"]\n").find("model 2"), std::string::npos);
  EXPECT_NE(error("models = [2, 3]\ncalibrate = true\n[set]\ncontact = \"hertz\"\n").find("calibrate"), std::string::npos);
  EXPECT_NE(error("models = [2]\nduration = 1.0\n[set]\ncontact = \"linear\"\n\"abutments.impact_stiffness\" = -1\n"),
            "no error");
}

}  // namespace
