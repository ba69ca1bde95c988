// The example run gives the same summary figures from a g++ and a clang++ build.
// ./quickstart test runs the other compiler's binary and points this test at its summary.

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/run/run.hpp"
#include "support.hpp"

namespace {

void compare(const nlohmann::json& a, const nlohmann::json& b, const std::string& path) {
  if (a.is_number_float() || b.is_number_float()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_LE(std::abs(x - y), 1e-12 * std::max(std::abs(x), std::abs(y))) << path << ": " << x << " vs " << y;
  } else if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      ASSERT_TRUE(b.contains(it.key())) << path << "." << it.key();
      compare(it.value(), b[it.key()], path + "." + it.key());
    }
  } else if (a.is_string() && path != ".bridge_file") {
    // A key's provenance ("file:line") names the file as each run was given it, one by an
    // absolute path and one by a relative one: compare the file name and line.
    const auto base = [&](const nlohmann::json& s) {
      const auto text = s.get<std::string>();
      return path.ends_with(".from") ? text.substr(text.find_last_of('/') + 1) : text;
    };
    EXPECT_EQ(base(a), base(b)) << path;
  } else if (a.is_number_integer() || a.is_boolean()) {
    EXPECT_EQ(a, b) << path;
  }
}

TEST(CrossCompiler, ExampleSummaryMatchesOtherBuild) {
  const char* other = std::getenv("BRIDGEPOUND_OTHER_SUMMARY");
  if (!other) GTEST_SKIP() << "BRIDGEPOUND_OTHER_SUMMARY not set (./quickstart test sets it)";
  std::ifstream in(other);
  ASSERT_TRUE(in) << other;
  const auto theirs = nlohmann::json::parse(in);
  const auto bridge = bridgepound::io::load_bridge_file(std::string(BRIDGEPOUND_SOURCE_DIR) +
                                                        "/examples/two-span-overcrossing.toml");
  const auto a = bridgepound::run::analyze(bridge, bridgepound::model::ModelKind::kGapSpring, false);
  const auto ours = bridgepound::io::summary_json(a);
  compare(ours, theirs, "");
}

}  // namespace
