// history.csv streamed to disk during the run (the `run` command) is the file written from
// the history kept in memory, byte for byte, for every model.

#include <cmath>
#include <filesystem>
#include <limits>
#include <cstring>
#include <random>
#include <string>

#include <fmt/format.h>

#include "bridgepound/io/outputs.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;
namespace fs = std::filesystem;

/// history.csv's header line for model m (as HistoryCsv writes it).
std::string slurp_header_of(const bp::model::Model& m) {
  std::string h = "t_s,deck_x_m,deck_v_m_s,deck_energy_J";
  for (int i = 0; i < m.dof(); ++i)
    if (i != m.deck) h += "," + m.masses[i].name + "_x_m," + m.masses[i].name + "_v_m_s";
  return h + ",input_J,kinetic_J,strain_J,damping_J,impact_dissipated_J,deck_impact_loss_J,equivalent_damper_J,"
             "balance_residual_J\n";
}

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

TEST(EventStream, StreamedFileEqualsTheOneFromMemoryOverManyBlocks) {
  // events.csv streamed in blocks of 4096 (the `run` command) is the file written from the
  // events kept in memory, byte for byte, and the summary (persistent contacts, the largest
  // impulse and closing speed) is the same: model 2 under a sine that keeps the deck
  // pounding (more than 15 000 events), and models 1 and 3.
  const fs::path dir = fs::temp_directory_path() / "bridgepound-event-stream";
  fs::remove_all(dir);
  fs::create_directories(dir / "memory");
  fs::create_directories(dir / "stream");
  auto b = example_bridge();
  b.analysis.dt_s = 0.005;
  b.left.equivalent_damping_N_s_per_m = b.right.equivalent_damping_N_s_per_m = 2e6;
  const auto g = sine(3.0, 1.5, 600.0, 0.005);
  for (auto kind : {bp::model::ModelKind::kClassicalImpact, bp::model::ModelKind::kGapSpring,
                    bp::model::ModelKind::kEquivalentDamper}) {
    const auto kept = bp::run::analyze(b, kind, g, false);
    ASSERT_FALSE(kept.events_streamed);
    bp::io::write_run_outputs(kept, dir / "memory");
    bp::io::EventsCsv csv(bp::model::build_model(b, kind), dir / "stream" / "events.csv");
    const auto streamed = bp::run::analyze(b, kind, g, false, nullptr, &csv);
    csv.close();
    bp::io::write_run_outputs(streamed, dir / "stream");
    EXPECT_TRUE(streamed.events_streamed);
    EXPECT_TRUE(streamed.result.events.empty()) << "nothing kept in memory";
    EXPECT_EQ(streamed.result.streamed_events.count, static_cast<long>(kept.result.events.size()));
    if (kind == bp::model::ModelKind::kClassicalImpact) {
      EXPECT_GT(kept.result.events.size(), 15000u);
    }
    const std::string a = slurp(dir / "memory" / "events.csv"), s = slurp(dir / "stream" / "events.csv");
    EXPECT_GT(a.size(), 1000u);
    EXPECT_TRUE(a == s) << bp::model::model_name(kind);
    EXPECT_EQ(slurp(dir / "memory" / "summary.json"), slurp(dir / "stream" / "summary.json"));
  }
  fs::remove_all(dir);
}

TEST(HistoryStream, EveryValueIsWrittenAsFmtWritesIt) {
  // The writer puts each value straight into its buffer, at most 25 characters a value:
  // the longest texts (negative, 17 digits, three-digit exponents), the non-finite ones, the
  // signed zeros and a million random bit patterns come out as fmt's "{}" writes them.
  bp::model::Model m;
  for (int i = 0; i < 3; ++i) m.masses.push_back({"m" + std::to_string(i), 1.0});
  m.deck = 1;
  const fs::path file = fs::temp_directory_path() / "bridgepound-history-values.csv";
  std::vector<double> values = {-1.2345678901234567e-308, -2.2250738585072014e-308, -4.9406564584124654e-324,
                                -1.7976931348623157e308, -0.00012345678901234567, -1234567890123456.7,
                                -0.0, 0.0, 1.0, 1e15, 1e16, 1e-4, 1e-5,
                                std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN()};
  std::mt19937_64 bits(20261223);
  while (values.size() < 1000000) {
    const std::uint64_t u = bits();
    double v;
    std::memcpy(&v, &u, sizeof v);
    values.push_back(v);
  }
  std::string expected = slurp_header_of(m);
  {
    bp::io::HistoryCsv csv(m, file);
    bp::integrate::Energy e;
    std::size_t at = 0;
    auto next = [&] { return values[at++ % values.size()]; };
    double x[3], v[3];
    for (std::size_t row = 0; row < values.size() / 14 + 1; ++row) {
      const double t = next(), de = next();
      for (int i = 0; i < 3; ++i) x[i] = next(), v[i] = next();
      e.input_J = next(), e.kinetic_J = next(), e.strain_J = next(), e.damping_J = next();
      e.impact_dissipated_J = next(), e.deck_impact_loss_J = next(), e.equivalent_damper_J = 0.0;
      csv.row(t, x, v, de, e);
      expected += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t, x[1], v[1], de, x[0], v[0], x[2],
                              v[2], e.input_J, e.kinetic_J, e.strain_J, e.damping_J, e.impact_dissipated_J,
                              e.deck_impact_loss_J, e.equivalent_damper_J, e.residual_J());
    }
    csv.close();
  }
  const std::string written = slurp(file);
  fs::remove(file);
  ASSERT_EQ(written.size(), expected.size());
  EXPECT_TRUE(written == expected);
}

}  // namespace
