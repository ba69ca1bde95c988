// Studies over suites of records (issue 24): a folder, a glob or a suite file as motions,
// every record scaled to a common intensity, and the spread across the records per point.

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "bridgepound/core/error.hpp"
#include "bridgepound/motion/spectrum.hpp"
#include "bridgepound/motion/suite.hpp"
#include "bridgepound/study/sensitivity.hpp"
#include "bridgepound/study/statistics.hpp"
#include "bridgepound/study/study.hpp"
#include "bridgepound/units/units.hpp"
#include "support.hpp"

namespace {

namespace bp = bridgepound;
namespace fs = std::filesystem;

const std::string kExampleDir = std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples";
constexpr double kG = bp::units::kStandardGravity_m_s2;

/// A fresh folder for one test's files, removed at its end.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / fmt::format("bp-suite-{}-{}", getpid(), counter()++);
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  static int& counter() {
    static int n = 0;
    return n;
  }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
};

/// A two-column record (t s, a g): a sine of `amplitude_g` at `hz` for 4 s.
std::string sine_record(double amplitude_g, double hz) {
  std::string out;
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.01 * i;
    out += fmt::format("{} {}\n", t, amplitude_g * std::sin(2.0 * M_PI * hz * t));
  }
  return out;
}

/// The column `name` of every row of results.csv (or statistics.csv), as text.
std::vector<std::string> column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) head.push_back(f);
  const auto at = static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::vector<std::string> f;
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    out.push_back(at < f.size() ? f[at] : "");
  }
  return out;
}

/// The example bridge with gaps so wide the deck never reaches an abutment: the deck on its
/// pier, a linear single-degree-of-freedom oscillator with 5 % damping.
std::string open_gap_bridge(const Scratch& s) {
  const std::string text = bptest::slurp(kExampleDir + "/two-span-overcrossing.toml");
  return s.write("open.toml", bptest::replace_once(text, "gap = 0.025", "gap = 5.0")).string();
}

TEST(SuiteStudy, FolderGlobAndSuiteFileNameTheirRecords) {
  Scratch s;
  s.write("b.at2.txt", "");
  s.write("a.AT2", "x"), s.write("c.at2", "x"), s.write("notes.txt", "x");
  const std::string at = s.dir.string() + "/";
  auto sources = [](const std::vector<bp::motion::SuiteRecord>& rs) {
    std::vector<std::string> out;
    for (const auto& r : rs) out.push_back(fs::path(r.source).filename().string());
    return out;
  };
  // A folder: its *.at2 in name order (any case); a glob: what it matches, in name order.
  EXPECT_EQ(sources(bp::motion::expand_suite(at, "s.toml", 3, "motions", 10)),
            (std::vector<std::string>{"a.AT2", "c.at2"}));
  EXPECT_EQ(sources(bp::motion::expand_suite(at + "*.txt", "s.toml", 3, "motions", 10)),
            (std::vector<std::string>{"b.at2.txt", "notes.txt"}));
  // A suite file: its lines, with their factors, paths relative to it.
  s.write("far.suite", "# far field\n c.at2 1.5\n\na.AT2   # the factor is 1\nbuiltin:synthetic 0.5\n");
  const auto suite = bp::motion::expand_suite(at + "far.suite", "s.toml", 3, "motions", 10);
  ASSERT_EQ(suite.size(), 3u);
  EXPECT_EQ(suite[0].source, (s.dir / "c.at2").string());
  EXPECT_EQ(suite[0].scale, 1.5);
  EXPECT_EQ(suite[1].scale, 1.0);
  EXPECT_EQ(suite[2].source, "builtin:synthetic");
  // What names no record, or too many, is an error naming the study's line and key.
  auto error = [](const std::string& entry, std::size_t max) {
    try {
      bp::motion::expand_suite(entry, "s.toml", 3, "motions", max);
    } catch (const bp::InputError& e) {
      EXPECT_EQ(e.info().file, "s.toml");
      EXPECT_EQ(e.info().line, 3);
      return e.info().expected;
    }
    return std::string("no error");
  };
  EXPECT_NE(error(at + "*.xyz", 10).find("matches at least one"), std::string::npos);
  EXPECT_NE(error(at + "*.at2", 0).find("at most 0 records"), std::string::npos);
  fs::create_directories(s.dir / "empty");
  EXPECT_NE(error(at + "empty", 10).find("*.at2 records"), std::string::npos);
  s.write("bad.suite", "c.at2 -2\n");
  try {
    bp::motion::expand_suite(at + "bad.suite", "s.toml", 3, "motions", 10);
    ADD_FAILURE() << "a factor of -2 was taken";
  } catch (const bp::InputError& e) {
    EXPECT_EQ(e.info().file, at + "bad.suite");
    EXPECT_EQ(e.info().line, 1);
    EXPECT_EQ(e.info().value, "-2");
  }
}

TEST(SuiteStudy, ASuiteFilesFactorScalesItsRecord) {
  // Linear in the record: the deck on its pier under a record at 1.5 moves 1.5 times as far
  // as under the record at 1 (the bridge's own motion.scale of 1 multiplied by it).
  Scratch s;
  const std::string bridge = open_gap_bridge(s);
  s.write("sine.txt", sine_record(0.1, 1.2));
  s.write("two.suite", "sine.txt\nsine.txt 1.5\n");
  const auto spec = bp::study::parse_study(
      fmt::format("bridge = \"{}\"\nmodels = [1]\nmotions = [\"two.suite\"]\nduration = 4.0\n", bridge), "s.toml", s.dir.string());
  ASSERT_EQ(spec.motions.size(), 2u);
  const std::string csv = bp::study::run_study(spec, {});
  EXPECT_EQ(column(csv, "scale"), (std::vector<std::string>{"1", "1.5"}));
  const auto peak = column(csv, "peak_abs_displacement_m");
  EXPECT_NEAR(std::stod(peak[1]) / std::stod(peak[0]), 1.5, 1e-12);
}

TEST(SuiteStudy, ScaledToAPgaEachMotionHasIt) {
  // Two records of different amplitude scaled to 0.1 g and 0.25 g: each case's factor times
  // its record's PGA is the target, and the linear deck's peak follows the target.
  Scratch s;
  const std::string bridge = open_gap_bridge(s);
  s.write("a.txt", sine_record(0.05, 1.2)), s.write("b.txt", sine_record(0.4, 1.2));
  const auto spec = bp::study::parse_study(fmt::format(R"(bridge = "{}"
models = [1]
motions = ["*.txt"]
duration = 4.0
[intensity]
measure = "pga"
value = ["0.1 g", "0.25 g"]
)", bridge), "s.toml", s.dir.string());
  const std::string csv = bp::study::run_study(spec, {});
  EXPECT_EQ(column(csv, "pga_g"), (std::vector<std::string>{"0.1", "0.25", "0.1", "0.25"}));
  const auto scale = column(csv, "scale"), peak = column(csv, "peak_abs_displacement_m");
  bp::motion::MotionRequest req;
  req.source = (s.dir / "a.txt").string();
  const double own_a = bp::motion::read_motion(req).pga_m_s2();
  req.source = (s.dir / "b.txt").string();
  const double own_b = bp::motion::read_motion(req).pga_m_s2();
  EXPECT_NEAR(std::stod(scale[0]) * own_a, 0.1 * kG, 1e-12);
  EXPECT_NEAR(std::stod(scale[3]) * own_b, 0.25 * kG, 1e-12);
  // Both records are the same sine: scaled to one PGA they are one motion.
  EXPECT_NEAR(std::stod(peak[0]), std::stod(peak[2]), 1e-12 * std::stod(peak[0]));
  EXPECT_NEAR(std::stod(peak[1]) / std::stod(peak[0]), 2.5, 1e-12);
}

TEST(SuiteStudy, ScaledToSaAtT1TheLinearDeckPeaksAtSd) {
  // The deck on its pier with 5 % damping is the spectrum's oscillator at T1: scaled to
  // Sa(T1) = 0.3 g, its peak displacement is Sd = Sa / w^2 exactly (both exact for a_g
  // linear between samples), whatever the record.
  Scratch s;
  const std::string bridge = open_gap_bridge(s);
  const auto spec = bp::study::parse_study(fmt::format(R"(bridge = "{}"
models = [1]
motions = ["builtin:synthetic", "builtin:synthetic?seed=7"]
[intensity]
measure = "sa"
value = "0.3 g"
)", bridge), "s.toml", s.dir.string());
  const std::string csv = bp::study::run_study(spec, {});
  const double w2 = 4.93e7 / 8.0e5;
  for (const auto& p : column(csv, "peak_abs_displacement_m")) {
    EXPECT_NEAR(std::stod(p), 0.3 * kG / w2, 1e-9 * 0.3 * kG / w2);
    BP_MEASURED("Sa(T1) scaling: deck peak / (Sa / w^2) - 1 = %.2e", std::stod(p) / (0.3 * kG / w2) - 1.0);
  }
  const auto scale = column(csv, "scale");
  EXPECT_NE(scale[0], scale[1]) << "two records, two factors";
}

TEST(SuiteStudy, IntensityInputsAreChecked) {
  auto error = [](const std::string& body) {
    try {
      bp::study::parse_study("bridge = \"two-span-overcrossing.toml\"\nmodels = [1]\n" + body, "s.toml", kExampleDir);
    } catch (const bp::InputError& e) {
      return fmt::format("{}:{}: {} = {}: {}", e.info().file, e.info().line, e.info().key, e.info().value,
                         e.info().expected);
    }
    return std::string("no error");
  };
  EXPECT_NE(error("[intensity]\nmeasure = \"pgv\"\nvalue = \"0.3 g\"\n").find("intensity.measure"), std::string::npos);
  EXPECT_NE(error("[intensity]\nmeasure = \"pga\"\nvalue = 0.3\n").find("with its unit"), std::string::npos);
  EXPECT_NE(error("[intensity]\nmeasure = \"pga\"\nvalue = \"3 in\"\n").find("intensity.value"), std::string::npos);
  EXPECT_NE(error("[intensity]\nmeasure = \"pga\"\nvalue = \"0.3 g\"\nperiod = \"1 s\"\n").find("go with measure"),
            std::string::npos);
  EXPECT_NE(error("[intensity]\nmeasure = \"sa\"\nvalue = \"0.3 g\"\nperiod = \"-1 s\"\n").find("T1"),
            std::string::npos);
  EXPECT_NE(error("[intensity]\nmeasure = \"sa\"\nvalue = \"0.3 g\"\nperiod = 1\nlevel = 2\n").find("unknown key"),
            std::string::npos);
  EXPECT_NE(error("[intensity]\nmeasure = \"pga\"\nvalue = \"0.3 g\"\n[set]\n\"motion.scale\" = 2\n")
                .find("set.motion.scale"),
            std::string::npos);
  EXPECT_NE(error("[intensity]\nmeasure = \"pga\"\nvalue = []\n").find("at least one"), std::string::npos);
  const std::string ok = error("[intensity]\nmeasure = \"sa\"\nvalue = { log = [\"0.1 g\", \"1 g\"], points = 3 }\n");
  EXPECT_EQ(ok, "no error");
}

TEST(SuiteStudy, StatisticsGroupEveryPointAcrossItsRecords) {
  // Three records x two points x one model: each point's outputs are spread over its three
  // rows; the empty calibration fields of model 1 are left out.
  const std::string csv =
      "case,motion,model,abutments.gap,peak_abs_displacement_m,impacts_left,calibration_reached,zeta_deck_on_pier\n"
      "0,a,classical-impact,0.01,1,3,true,0.1\n"
      "1,a,classical-impact,0.02,2,1,false,0.2\n"
      "2,a,gap-spring,0.01,5,0,,\n"
      "3,\"b,c\",classical-impact,0.01,4,5,true,0.3\n"
      "4,\"b,c\",classical-impact,0.02,8,2,true,0.6\n"
      "5,\"b,c\",gap-spring,0.01,6,0,,\n"
      "6,d,classical-impact,0.01,16,7,true,0.9\n"
      "7,d,classical-impact,0.02,32,3,true,1.2\n"
      "8,d,gap-spring,0.01,7,0,,\n";
  const auto st = bp::study::statistics(csv);
  EXPECT_EQ(st.columns, (std::vector<std::string>{"model", "abutments.gap"}));
  auto find = [&](const std::string& model, const std::string& gap, const std::string& out) {
    for (const auto& r : st.rows)
      if (r.point[0] == model && r.point[1] == gap && r.output == out) return r.spread;
    ADD_FAILURE() << model << " " << gap << " " << out << " is missing";
    return bp::core::Spread{};
  };
  const auto p = find("classical-impact", "0.01", "peak_abs_displacement_m");
  EXPECT_EQ(p.count, 3);
  EXPECT_EQ(p.median, 4.0);
  EXPECT_NEAR(p.log_std, 2.0 * std::log(2.0), 1e-15);  // ln 1, ln 4, ln 16: steps of 2 ln 2
  EXPECT_NEAR(p.p16, 1.0 + 0.32 * 3.0, 1e-14);         // h = 2 x 0.16 between 1 and 4
  EXPECT_EQ(find("classical-impact", "0.02", "impacts_left").median, 2.0);
  EXPECT_EQ(find("classical-impact", "0.02", "reached_fraction").median, 2.0 / 3.0);
  EXPECT_EQ(find("gap-spring", "0.01", "peak_abs_displacement_m").median, 6.0);
  for (const auto& r : st.rows) EXPECT_FALSE(r.point[0] == "gap-spring" && r.output == "zeta_deck_on_pier");
  // Rows in the order of the points' first rows: the first point's outputs first.
  EXPECT_EQ(st.rows.front().output, "peak_abs_displacement_m");
  EXPECT_EQ(st.rows.front().point[1], "0.01");
  const std::string text = st.csv();
  EXPECT_EQ(text.substr(0, text.find('\n')), "model,abutments.gap,output,records,median,log_std,p16,p84");
}

}  // namespace

namespace {

TEST(SuiteStudy, TheExampleStudiesReadAsTheirCommentsSay) {
  // examples/suite-study.toml: the 11 records of synthetic.suite at 10 stripes of Sa;
  // examples/sensitivity-study.toml: those records and four ranges, five factors.
  const auto ida = bp::study::load_study(kExampleDir + "/suite-study.toml");
  EXPECT_EQ(ida.motions.size(), 11u);
  EXPECT_EQ(ida.intensity.values_m_s2.size(), 10u);
  EXPECT_EQ(ida.intensity.measure, bp::study::IntensityMeasure::kSa);
  EXPECT_EQ(bp::study::cases(ida).size(), 11u * 10u * 2u);
  const auto s = bp::study::load_study(kExampleDir + "/sensitivity-study.toml");
  bp::study::SensitivityOptions o;
  o.output = "impact_effect";
  o.samples = 16;
  const auto d = bp::study::sensitivity_design(s, o);
  ASSERT_EQ(d.factors.size(), 5u);
  EXPECT_EQ(d.factors[0].name, "motion");
  for (std::size_t f = 1; f < 5; ++f) EXPECT_EQ(d.factors[f].levels, 0u) << d.factors[f].name << " is a range";
}

}  // namespace
