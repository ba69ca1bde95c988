// bridgepound paper: every figure of the study is produced with its data, script and a
// sentence, and the report says plainly which records stood in.

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/report/paper.hpp"
#include "bridgepound/report/plot.hpp"
#include "support.hpp"

namespace {

namespace bp = bridgepound;
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("bridgepound-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}


TEST(Paper, EmbeddedExampleIsTheExampleFile) {
  const auto a = bp::io::parse_bridge(bp::report::example_bridge_toml(), "embedded");
  const auto b = bp::io::load_bridge_file(std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-span-overcrossing.toml");
  EXPECT_EQ(a.deck_mass_kg, b.deck_mass_kg);
  EXPECT_EQ(a.right.stiffness_N_per_m, b.right.stiffness_N_per_m);
  EXPECT_EQ(a.left.gap_m, b.left.gap_m);
  EXPECT_EQ(a.right.restitution, b.right.restitution);
}

/// Every mention of the paper's records in `text` is as a stand-in's ("synthetic stand-in for
/// El Centro 1940"), where no record was found.
bool only_as_stand_in(const std::string& text) {
  for (const std::string name : {"El Centro 1940", "Whittier 1987"}) {
    const std::string as = "stand-in for " + name;
    for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1))
      if (at < as.size() - name.size() || text.compare(at - (as.size() - name.size()), as.size(), as) != 0) return false;
  }
  return true;
}

TEST(Paper, WithoutRecordsSaysSoAndWritesEveryFigure) {
  const fs::path d = fresh_dir("paper-synthetic");
  bp::report::PaperOptions o;
  o.figures = false;  // data and scripts only: the PNG path is tested in Plot.*
  o.inverse_study = false;
  o.suite_samples = 128;  // (the suite's part with the stand-ins, its Sobol indices on a small sample)
  const auto r = bp::report::run_paper(o, d);
  EXPECT_EQ(r.el_centro_source.rfind("builtin:synthetic", 0), 0u);
  EXPECT_NE(bptest::slurp(d / "report.md").find("over 11 records (synthetic stand-ins"), std::string::npos);
  // Two stand-ins are two different records, each named as a stand-in wherever it appears.
  EXPECT_EQ(r.whittier_source.rfind("builtin:synthetic?seed=", 0), 0u) << r.whittier_source;
  const std::string md = bptest::slurp(d / "report.md");
  EXPECT_NE(md.find("A real record was not found"), std::string::npos);
  ASSERT_GE(r.figures.size(), 12u);
  EXPECT_NE(md.find("## A bridge of two frames"), std::string::npos);
  for (const char* fig : {"fig04", "fig05", "fig06", "fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "fig13",
                          "fig14", "fig15", "fig17", "fig18", "fig19", "fig20", "fig21", "fig22", "fig23", "fig24"}) {
    bool found = false;
    for (const auto& f : r.figures) {
      if (f.name.rfind(fig, 0) != 0) continue;
      found = true;
      EXPECT_TRUE(fs::exists(d / (f.name + ".dat"))) << f.name;
      EXPECT_TRUE(fs::exists(d / (f.name + ".gp"))) << f.name;
      EXPECT_FALSE(f.sentence.empty()) << f.name;
      EXPECT_NE(md.find(f.sentence), std::string::npos) << f.name;
      // (Its sentence may name the paper's own figure's record: "The paper's figure 4: ... Whittier 1987".)
      for (const std::string& text : {f.caption, bptest::slurp(d / (f.name + ".gp"))})
        EXPECT_TRUE(only_as_stand_in(text)) << f.name << ": " << text.substr(0, 300);
    }
    EXPECT_TRUE(found) << fig;
  }
  for (const auto& f : r.figures) {
    if (f.name.rfind("fig06", 0) == 0) {
      EXPECT_NE(f.caption.find("synthetic stand-in for Whittier 1987"), std::string::npos);
    }
  }
  fs::remove_all(d);
}

TEST(Paper, FiguresFourToElevenAreThePapersOneToOne) {
  const fs::path d = fresh_dir("paper-one-to-one");
  bp::report::PaperOptions o;
  o.motions_dir = BRIDGEPOUND_SHARED_MOTIONS;  // (stand-ins where absent: the names still say which record)
  o.figures = false;
  o.inverse_study = false;
  o.suite_study = false;
  const auto r = bp::report::run_paper(o, d);
  std::map<std::string, const bp::report::PaperFigure*> by_number;
  for (const auto& f : r.figures) by_number[f.name.substr(0, 5)] = &f;
  // The paper: "Figure 6. Variation of deck displacement with abutment stiffness for the
  // Whittier earthquake", "Figure 7. ... for the El Centro earthquake".
  ASSERT_TRUE(by_number.count("fig06") && by_number.count("fig07"));
  EXPECT_NE(by_number["fig06"]->caption.find("Figure 6: maximum deck displacement against abutment stiffness"), std::string::npos);
  EXPECT_NE(by_number["fig06"]->caption.find("Whittier 1987"), std::string::npos) << by_number["fig06"]->caption;
  EXPECT_NE(by_number["fig07"]->caption.find("El Centro 1940"), std::string::npos) << by_number["fig07"]->caption;
  for (const char* fig : {"fig04", "fig05"})
    EXPECT_NE(by_number[fig]->caption.find("Whittier 1987"), std::string::npos) << fig;
  // Figures 8 to 11: model 3 with the paper's assumed damping ratio beside the calibrated one.
  const std::pair<const char*, const char*> assumed[] = {{"fig08", "3"}, {"fig09", "3"}, {"fig10", "6"}, {"fig11", "6"}};
  for (const auto& [fig, zeta] : assumed) {
    ASSERT_TRUE(by_number.count(fig)) << fig;
    const auto* f = by_number[fig];
    EXPECT_NE(f->caption.find(std::string("Figure ") + (fig[4] == '8' ? "8" : fig[4] == '9' ? "9" : fig[3] == '1' && fig[4] == '0' ? "10" : "11")),
              std::string::npos) << f->caption;
    EXPECT_NE(f->caption.find("El Centro 1940"), std::string::npos) << f->caption;
    const std::string gp = bptest::slurp(d / (f->name + ".gp"));
    EXPECT_NE(gp.find(std::string("model 3, the paper's ") + zeta + " %"), std::string::npos) << f->name;
    EXPECT_NE(gp.find("model 3, calibrated"), std::string::npos) << f->name;
  }
  const std::string md = bptest::slurp(d / "report.md");
  for (const char* row : {"| assumed 3 % (the paper's) |", "| assumed 6 % (the paper's) |", "| calibrated (L3 = L2) |"})
    EXPECT_NE(md.find(row), std::string::npos) << row;
  // The header states the bridge, the damping and the integrator; each conclusion is tested.
  for (const char* s : {"- **Bridge**:", "- **Damping**: none in the structure", "- **Integrator**: figures 4 to 11 with "
                        "the study's method, Wilson theta = 1.4 at dt = 0.005 s", "(i) *", "(ii) *", "(iii) *"})
    EXPECT_NE(md.find(s), std::string::npos) << s;
  EXPECT_GT(r.analyses, 1000);
  fs::remove_all(d);
}

TEST(Paper, WithTheSharedRecordsNamesThem) {
  const fs::path motions = BRIDGEPOUND_SHARED_MOTIONS;
  if (!fs::exists(motions / "elcentro-1940-ns-peer-i-elc180.at2"))
    GTEST_SKIP() << "shared records absent (" << motions << "): skipped";
  const fs::path d = fresh_dir("paper-records");
  bp::report::PaperOptions o;
  o.motions_dir = motions;
  o.figures = bp::report::gnuplot_available();
  o.suite_samples = 512;  // (the suite's Sobol indices on a smaller sample than the report's)
  const auto r = bp::report::run_paper(o, d);
  EXPECT_NE(r.el_centro_source.find("elcentro-1940"), std::string::npos);
  EXPECT_NE(r.whittier_source.find("whittier-1987"), std::string::npos);
  const std::string md = bptest::slurp(d / "report.md");
  EXPECT_EQ(md.find("A real record was not found"), std::string::npos);
  // The study the paper asked for: every record of the folder, the design chart's table
  // over them, the damper's limits and the fragility with and without the impacts.
  std::size_t records = 0;
  for (const auto& e : fs::directory_iterator(motions)) records += e.path().extension() == ".at2";
  EXPECT_NE(md.find(fmt::format("over {} records (every *.at2 of the records' folder)", records)), std::string::npos);
  EXPECT_NE(md.find(fmt::format(" of {} | ", records)), std::string::npos) << "each row: reached n of the records";
  for (const char* s : {"| e | reached | L2 <= 0 | median zeta (%) |", "| e | recommended zeta (%) |", "| abutment mass / deck mass |",
                        "| model 2 (impacts) |", "(ii and iii, over a suite)"})
    EXPECT_NE(md.find(s), std::string::npos) << s;
  if (o.figures) {
    for (const auto& f : r.figures) EXPECT_GT(fs::file_size(d / (f.name + ".png")), 1000u) << f.name;
  }
  fs::remove_all(d);
}

}  // namespace
