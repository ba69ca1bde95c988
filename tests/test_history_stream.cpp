// history.csv streamed to disk during the run (the `run` command) is the file written from
// the history kept in memory, byte for byte, for every model.

#include <filesystem>

#include "bridgepound/io/outputs.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
namespace fs = std::filesystem;

TEST(HistoryStream, StreamedFileEqualsTheOneFromMemory) {
  const fs::path dir = fs::temp_directory_path() / "bridgepound-history-stream";
  fs::remove_all(dir);
  fs::create_directories(dir / "memory");
  fs::create_directories(dir / "stream");
  auto b = example_bridge();
  b.analysis.dt_s = 0.005;
  b.analysis.output_stride = 3;  // decimated, and the last step written too
  b.left.equivalent_damping_N_s_per_m = b.right.equivalent_damping_N_s_per_m = 2e6;  // model 3
  const auto g = record_10s();
  for (auto kind : {bp::model::ModelKind::kGapSpring, bp::model::ModelKind::kClassicalImpact,
                    bp::model::ModelKind::kEquivalentDamper}) {
    const auto kept = bp::run::analyze(b, kind, g, true);
    ASSERT_FALSE(kept.history_streamed);
    ASSERT_GT(kept.result.history.t_s.size(), 600u);
    bp::io::write_run_outputs(kept, dir / "memory");

    bp::io::HistoryCsv csv(bp::model::build_model(b, kind), dir / "stream" / "history.csv");
    const auto streamed = bp::run::analyze(b, kind, g, true, &csv);
    csv.close();
    EXPECT_TRUE(streamed.history_streamed);
    EXPECT_TRUE(streamed.result.history.t_s.empty()) << "nothing kept in memory";
    EXPECT_EQ(streamed.result.deck_peak_abs_x_m, kept.result.deck_peak_abs_x_m);
    const std::string a = slurp(dir / "memory" / "history.csv"), s = slurp(dir / "stream" / "history.csv");
    EXPECT_GT(a.size(), 10000u);
    EXPECT_EQ(a, s) << bp::model::model_name(kind);
  }
  fs::remove_all(dir);
}

}  // namespace
