// bridgepound paper: every figure of the study is produced with its data, script and a
// sentence, and the report says plainly which records stood in.

#include <filesystem>
#include <fstream>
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

TEST(Paper, WithoutRecordsSaysSoAndWritesEveryFigure) {
  const fs::path d = fresh_dir("paper-synthetic");
  bp::report::PaperOptions o;
  o.figures = false;  // data and scripts only: the PNG path is tested in Plot.*
  const auto r = bp::report::run_paper(o, d);
  EXPECT_EQ(r.el_centro_source.rfind("builtin:synthetic", 0), 0u);
  const std::string md = bptest::slurp(d / "report.md");
  EXPECT_NE(md.find("The real records were not found"), std::string::npos);
  ASSERT_GE(r.figures.size(), 12u);
  for (const char* fig : {"fig04", "fig05", "fig06", "fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "fig13",
                          "fig14", "fig15"}) {
    bool found = false;
    for (const auto& f : r.figures) {
      if (f.name.rfind(fig, 0) != 0) continue;
      found = true;
      EXPECT_TRUE(fs::exists(d / (f.name + ".dat"))) << f.name;
      EXPECT_TRUE(fs::exists(d / (f.name + ".gp"))) << f.name;
      EXPECT_FALSE(f.sentence.empty()) << f.name;
      EXPECT_NE(md.find(f.sentence), std::string::npos) << f.name;
    }
    EXPECT_TRUE(found) << fig;
  }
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
  const auto r = bp::report::run_paper(o, d);
  EXPECT_NE(r.el_centro_source.find("elcentro-1940"), std::string::npos);
  EXPECT_NE(r.whittier_source.find("whittier-1987"), std::string::npos);
  const std::string md = bptest::slurp(d / "report.md");
  EXPECT_EQ(md.find("The real records were not found"), std::string::npos);
  if (o.figures) {
    for (const auto& f : r.figures) EXPECT_GT(fs::file_size(d / (f.name + ".png")), 1000u) << f.name;
  }
  fs::remove_all(d);
}

}  // namespace
