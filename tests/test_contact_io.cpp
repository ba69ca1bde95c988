// Contact laws at the edges (issue 9): the bridge-file keys abutments.impact_stiffness and
// abutments.hertz_stiffness (units, per side, every rejected value naming file, line, key and
// value), `run --model 2 --contact LAW` and `bridgepound contacts`.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bridgepound/contact/analysis.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "support.hpp"

namespace {

namespace fs = std::filesystem;
namespace bp = bridgepound;
namespace io = bridgepound::io;

constexpr double kKip_N = 4448.2216152605;
constexpr double kInch_m = 0.0254;

const std::string kBridge = R"(title = "contact test bridge"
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
impact_stiffness = 2.5e9
hertz_stiffness = "25000 kip/in^1.5"
[motion]
source = "builtin:sine?amplitude=3&frequency=1.2&duration=3&dt=0.01"
[analysis]
dt = 0.01
)";

long line_of(const std::string& text, const std::string& needle) {
  long n = 1;
  for (std::size_t p = 0, q; (q = text.find('\n', p)) != std::string::npos; p = q + 1, ++n)
    if (text.compare(p, needle.size(), needle) == 0) return n;
  return 0;
}

TEST(ContactBridgeFile, StiffnessKeysInSiAndWithUnits) {
  const auto b = io::parse_bridge(kBridge, "b.toml");
  EXPECT_DOUBLE_EQ(*b.left.impact_stiffness_N_per_m, 2.5e9);
  const double kh = 25000.0 * kKip_N / std::pow(kInch_m, 1.5);
  EXPECT_NEAR(*b.right.hertz_stiffness_N_per_m1_5 / kh, 1.0, 1e-12);
  EXPECT_NEAR(kh, 2.747e10, 1e7);
  const auto c = io::parse_bridge(
      bptest::replace_once(bptest::replace_once(kBridge, "hertz_stiffness = \"25000 kip/in^1.5\"",
                                                "hertz_stiffness = \"2 kN/mm^1.5\""),
                           "impact_stiffness = 2.5e9", "impact_stiffness = \"850 kip/in\""),
      "b.toml");
  EXPECT_NEAR(*c.left.hertz_stiffness_N_per_m1_5, 2e3 / std::pow(1e-3, 1.5), 1e-3);
  EXPECT_NEAR(*c.left.impact_stiffness_N_per_m, 850 * kKip_N / kInch_m, 1e-3);
}

TEST(ContactBridgeFile, PerSideOverride) {
  const auto b = io::parse_bridge(kBridge + "[abutments.left]\nimpact_stiffness = 1e9\nhertz_stiffness = 3e10\n", "b.toml",
                                  {}, ".");
  EXPECT_DOUBLE_EQ(*b.left.impact_stiffness_N_per_m, 1e9);
  EXPECT_DOUBLE_EQ(*b.right.impact_stiffness_N_per_m, 2.5e9);
  EXPECT_DOUBLE_EQ(*b.left.hertz_stiffness_N_per_m1_5, 3e10);
}

struct Rejected {
  const char* from;
  const char* to;
  const char* key;
  const char* value;
};

class ContactBridgeFileRejects : public ::testing::TestWithParam<Rejected> {};

TEST_P(ContactBridgeFileRejects, WithFileLineKeyAndValue) {
  const auto& c = GetParam();
  const std::string text = bptest::replace_once(kBridge, c.from, c.to);
  try {
    io::parse_bridge(text, "bad.toml");
    FAIL() << "accepted " << c.to;
  } catch (const bp::InputError& e) {
    EXPECT_EQ(e.info().file, "bad.toml");
    EXPECT_EQ(e.info().key, c.key);
    EXPECT_EQ(e.info().value, c.value);
    EXPECT_EQ(e.info().line, line_of(text, std::string(c.to).substr(0, std::string(c.to).find(' '))));
    EXPECT_FALSE(e.info().expected.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Values, ContactBridgeFileRejects,
    ::testing::Values(Rejected{"impact_stiffness = 2.5e9", "impact_stiffness = 0", "abutments.impact_stiffness", "0"},
                      Rejected{"impact_stiffness = 2.5e9", "impact_stiffness = -1e9", "abutments.impact_stiffness", "-1e9"},
                      Rejected{"impact_stiffness = 2.5e9", "impact_stiffness = \"2 kg\"", "abutments.impact_stiffness", "2 kg"},
                      Rejected{"hertz_stiffness = \"25000 kip/in^1.5\"", "hertz_stiffness = \"25000 kip/in\"",
                               "abutments.hertz_stiffness", "25000 kip/in"},
                      Rejected{"hertz_stiffness = \"25000 kip/in^1.5\"", "hertz_stiffness = \"25000 kip/s^1.5\"",
                               "abutments.hertz_stiffness", "25000 kip/s^1.5"},
                      Rejected{"hertz_stiffness = \"25000 kip/in^1.5\"", "hertz_stiffness = 0", "abutments.hertz_stiffness", "0"},
                      Rejected{"hertz_stiffness = \"25000 kip/in^1.5\"", "hertz_stiffness = true",
                               "abutments.hertz_stiffness", "true"}),
    [](const auto& info) { return "case" + std::to_string(info.index); });

TEST(ContactBridgeFile, ZeroRestitutionForHertzdampNamesItsLine) {
  const std::string text = bptest::replace_once(kBridge, "restitution = 0.6", "restitution = 0.0");
  const auto b = io::parse_bridge(text, "b.toml");
  try {
    bp::contact::build_contact_model(b, bp::contact::ContactLaw::kHertzdamp);
    FAIL();
  } catch (const bp::InputError& e) {
    EXPECT_EQ(e.info().file, "b.toml");
    EXPECT_EQ(e.info().line, line_of(text, "restitution"));
    EXPECT_EQ(e.info().key, "abutments.left.restitution");
  }
}

// ---- the command line ----

const std::string kCli = BRIDGEPOUND_CLI;

struct Out {
  int status = -1;
  std::string out, err;
};

class ContactCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("bridgepound-contact-cli-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "b.toml") << kBridge;
  }
  void TearDown() override { fs::remove_all(dir_); }
  Out run(const std::string& args) const {
    const std::string cmd = "cd '" + dir_.string() + "' && '" + kCli + "' " + args + " >out.txt 2>err.txt";
    const int raw = std::system(cmd.c_str());
    Out o;
    o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    o.out = bptest::slurp(dir_ / "out.txt");
    o.err = bptest::slurp(dir_ / "err.txt");
    return o;
  }
  fs::path dir_;
};

TEST_F(ContactCli, ContactOnlyWithModel2) {
  const auto r = run("run b.toml --model 1 --contact hertz --out r1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--contact"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("model 2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "r1"));
  const auto u = run("run b.toml --model 2 --contact spring --out r2");
  EXPECT_EQ(u.status, 2);
  EXPECT_NE(u.err.find("'spring'"), std::string::npos) << u.err;
}

TEST_F(ContactCli, MissingStiffnessIsBadInput) {
  std::ofstream(dir_ / "n.toml") << bptest::replace_once(kBridge, "impact_stiffness = 2.5e9\n", "");
  const auto r = run("run n.toml --model 2 --contact linear --out r");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("n.toml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("impact_stiffness"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

TEST_F(ContactCli, ClassicalIsTheModel2Engine) {
  ASSERT_EQ(run("run b.toml --model 2 --out plain").status, 0);
  ASSERT_EQ(run("run b.toml --model 2 --contact classical --out classical").status, 0);
  EXPECT_EQ(bptest::slurp(dir_ / "plain" / "history.csv"), bptest::slurp(dir_ / "classical" / "history.csv"));
  EXPECT_EQ(bptest::slurp(dir_ / "plain" / "events.csv"), bptest::slurp(dir_ / "classical" / "events.csv"));
}

TEST_F(ContactCli, RunWithAContactLawWritesTheRunFilesAndContacts) {
  const auto r = run("run b.toml --model 2 --contact jankowski --out j");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"summary.json", "history.csv", "events.csv", "contacts.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "j" / f)) << f;
  const auto j = nlohmann::json::parse(bptest::slurp(dir_ / "j" / "summary.json"));
  EXPECT_EQ(j["model"], "classical-impact");
  EXPECT_EQ(j["contact"]["law"], "jankowski");
  EXPECT_EQ(j["integrator"]["name"], "dormand-prince-5(4)");
  EXPECT_GT(j["impacts"]["count"].get<int>(), 0);
  EXPECT_LT(j["energy"]["balance_error_rel"].get<double>(), 1e-7);
  EXPECT_NEAR(j["contact"]["elements"]["right"]["damping_ratio"].get<double>(), 0.459, 1e-3);
}

TEST_F(ContactCli, ContactsCommandWritesTablesAndFigures) {
  const auto r = run("contacts b.toml --stiffness-factors 0.1,10 --out c");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"comparison.csv", "comparison.md", "restitution.csv", "restitution.md", "stiffness_sweep.csv",
                        "report.md", "stiffness_convergence.gp", "stiffness_convergence.dat", "restitution.gp",
                        "contacts_deck_displacement.gp", "runs/hertzdamp/summary.json", "runs/classical/history.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "c" / f)) << f;
  const std::string csv = bptest::slurp(dir_ / "c" / "comparison.csv");
  for (const char* law : {"classical,", "linear,", "kelvin-voigt,", "hertz,", "hertzdamp,", "hertzdamp-md2006,", "jankowski,"})
    EXPECT_NE(csv.find(std::string("\n") + law), std::string::npos) << law;
  EXPECT_NE(r.out.find("e_eff at e = 0.4"), std::string::npos);
  // The report compares the record's run with one collision in the numbers of this run, not
  // in words that held for one record only.
  const std::string report = bptest::slurp(dir_ / "c" / "report.md");
  EXPECT_NE(report.find("Effective e on this record against one collision of the two masses at e = 0.6"),
            std::string::npos) << report;
  EXPECT_NE(report.find("At the end of this record: classical "), std::string::npos) << report;
  EXPECT_EQ(report.find("lose almost nothing"), std::string::npos) << report;
  const auto bad = run("contacts b.toml --restitution 0 --out d");
  EXPECT_EQ(bad.status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "d"));
}

}  // namespace
