// Sobol indices (study/sensitivity.hpp): the estimators on a function whose indices are
// known in closed form, the design's mapping of a study's factors, and a key the model
// does not read getting indices of exactly 0.

#include <fmt/format.h>

#include <cmath>
#include <set>
#include <sstream>

#include "bridgepound/core/error.hpp"
#include "bridgepound/study/sensitivity.hpp"
#include "bridgepound/study/study.hpp"
#include "support.hpp"

namespace {

namespace bp = bridgepound;
namespace st = bridgepound::study;

const std::string kExampleDir = std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples";

/// Ishigami and Homma's function on [-pi, pi]^3, a = 7, b = 0.1, and its indices in closed
/// form (Saltelli et al., Global Sensitivity Analysis: The Primer, 2008, §1.2 / §4.9):
/// V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2, V1 = (1 + b pi^4/5)^2 / 2, V2 = a^2/8,
/// V13 = b^2 pi^8 (1/18 - 1/50), V3 = 0.
struct Ishigami {
  static constexpr double a = 7.0, b = 0.1;
  static double f(const std::vector<double>& u) {
    const double x1 = M_PI * (2 * u[0] - 1), x2 = M_PI * (2 * u[1] - 1), x3 = M_PI * (2 * u[2] - 1);
    return std::sin(x1) + a * std::sin(x2) * std::sin(x2) + b * std::pow(x3, 4) * std::sin(x1);
  }
  static double variance() { return a * a / 8 + b * std::pow(M_PI, 4) / 5 + b * b * std::pow(M_PI, 8) / 18 + 0.5; }
  static std::vector<double> first() {
    const double v = variance();
    return {0.5 * std::pow(1 + b * std::pow(M_PI, 4) / 5, 2) / v, a * a / 8 / v, 0.0};
  }
  static std::vector<double> total() {
    const double v = variance(), v13 = b * b * std::pow(M_PI, 8) * (1.0 / 18 - 1.0 / 50);
    return {(0.5 * std::pow(1 + b * std::pow(M_PI, 4) / 5, 2) + v13) / v, a * a / 8 / v, v13 / v};
  }
};

st::SobolIndices ishigami(std::size_t n, int bootstrap) {
  std::vector<double> f;
  for (const auto& u : st::saltelli_design(3, n)) f.push_back(Ishigami::f(u));
  return st::sobol_indices(f, 3, n, bootstrap);
}

TEST(Sensitivity, IshigamiIndicesLieInTheirIntervals) {
  const auto s1 = Ishigami::first(), stot = Ishigami::total();
  const auto ix = ishigami(8192, 1000);
  for (int i = 0; i < 3; ++i) {
    const auto& x = ix.factors[i];
    EXPECT_LE(x.first_order_low, s1[i]) << "S" << i + 1;
    EXPECT_GE(x.first_order_high, s1[i]) << "S" << i + 1;
    EXPECT_LE(x.total_low, stot[i]) << "ST" << i + 1;
    EXPECT_GE(x.total_high, stot[i]) << "ST" << i + 1;
    EXPECT_NEAR(x.first_order, s1[i], 0.03);
    EXPECT_NEAR(x.total, stot[i], 0.03);
    BP_MEASURED("Ishigami N = 8192: S%d = %.4f [%.4f, %.4f] (exact %.4f), ST%d = %.4f [%.4f, %.4f] (exact %.4f)", i + 1,
                x.first_order, x.first_order_low, x.first_order_high, s1[i], i + 1, x.total, x.total_low,
                x.total_high, stot[i]);
  }
  EXPECT_NEAR(ix.variance, Ishigami::variance(), 0.02 * Ishigami::variance());
}

TEST(Sensitivity, IshigamiEstimatesConvergeWithTheSample) {
  // The largest error of the six indices falls as N grows (quasi-Monte Carlo: about 1 / N
  // at best, 1 / sqrt(N) at worst): from N = 256 to 16384 by at least a factor 8 = sqrt(64).
  auto worst = [](std::size_t n) {
    const auto ix = ishigami(n, 0);
    double e = 0.0;
    for (int i = 0; i < 3; ++i)
      e = std::max({e, std::abs(ix.factors[i].first_order - Ishigami::first()[i]),
                    std::abs(ix.factors[i].total - Ishigami::total()[i])});
    return e;
  };
  const double small = worst(256), large = worst(16384);
  BP_MEASURED("Ishigami: largest index error %.3e at N = 256, %.3e at N = 16384", small, large);
  EXPECT_LT(large * 8.0, small);
}

TEST(Sensitivity, TheDesignHoldsEveryPoint) {
  // Saltelli's design: A, B, then A with column i from B.
  const auto p = st::saltelli_design(2, 4);
  ASSERT_EQ(p.size(), 16u);
  for (std::size_t j = 0; j < 4; ++j) {
    EXPECT_EQ(p[8 + j][0], p[4 + j][0]);
    EXPECT_EQ(p[8 + j][1], p[j][1]);
    EXPECT_EQ(p[12 + j][0], p[j][0]);
    EXPECT_EQ(p[12 + j][1], p[4 + j][1]);
    for (const auto& x : p[j]) EXPECT_TRUE(x >= 0.0 && x < 1.0);
  }
  EXPECT_THROW(st::sobol_indices(std::vector<double>(15, 1.0), 2, 4, 0), std::invalid_argument);
  const auto flat = st::sobol_indices(std::vector<double>(16, 3.0), 2, 4, 10);
  EXPECT_EQ(flat.factors[0].first_order, 0.0) << "a constant output: no variance to share";
}

TEST(Sensitivity, AStudysFactorsMapToTheirRangesAndLists) {
  const auto s = st::parse_study(R"(
bridge = "two-span-overcrossing.toml"
models = [1, 2]
motions = ["builtin:synthetic", "builtin:synthetic?seed=3"]
duration = 2.0
[vary]
"abutments.stiffness" = { log = [1e7, 1e9], points = 2 }
"abutments.restitution" = [0.4, 0.6, 0.8]
[[together]]
"abutments.left.gap" = { linear = ["1 in", "2 in"], points = 2 }
"abutments.right.gap" = { linear = ["2 in", "1 in"], points = 2 }
)", "s.toml", kExampleDir);
  st::SensitivityOptions o;
  o.samples = 16;
  o.output = "impact_effect";
  const auto d = st::sensitivity_design(s, o);
  ASSERT_EQ(d.factors.size(), 4u);
  EXPECT_EQ(d.factors[0].name, "motion");
  EXPECT_EQ(d.factors[0].levels, 2u);
  EXPECT_EQ(d.factors[2].levels, 3u);
  EXPECT_EQ(d.factors[3].name, "abutments.left.gap + abutments.right.gap");
  EXPECT_EQ(d.spec.explicit_cases.size(), 16u * 6u * 2u) << "N (k + 2) points, models 1 and 2 at each";
  std::set<std::size_t> motions, restitutions;
  for (const auto& c : d.spec.explicit_cases) {
    motions.insert(c.motion), restitutions.insert(c.values[1]);
    const double k = std::stod(d.spec.vary[0].values[c.values[0]]);
    EXPECT_TRUE(k >= 1e7 && k <= 1e9) << k;
    // The together group's keys at one fraction: left + right = 3 in.
    const auto left = d.spec.vary[2].values[c.values[2]], right = d.spec.vary[3].values[c.values[3]];
    EXPECT_NEAR(std::stod(left.substr(1)) + std::stod(right.substr(1)), 3.0, 1e-12) << left << " " << right;
  }
  EXPECT_EQ(motions.size(), 2u);
  EXPECT_EQ(restitutions.size(), 3u);
  // What cannot be asked: no factor; an output for several models without --model.
  o.output = "peak_abs_displacement_m";
  EXPECT_THROW(st::sensitivity_design(s, o), bp::InputError);
  o.model = bp::model::ModelKind::kEquivalentDamper;
  EXPECT_THROW(st::sensitivity_design(s, o), bp::InputError) << "model 3 is not one of the study's";
  auto none = st::parse_study("bridge = \"two-span-overcrossing.toml\"\nmodels = [1]\n", "s.toml", kExampleDir);
  EXPECT_THROW(st::sensitivity_design(none, {}), bp::InputError);
}

TEST(Sensitivity, AKeyTheModelDoesNotReadHasIndicesOfZero) {
  // Model 1 (gap springs) has no restitution: varying it changes nothing, so f_ABi = f_A
  // at every point and both its indices are 0 exactly; the gap takes the whole variance.
  const auto s = st::parse_study(R"(
bridge = "two-span-overcrossing.toml"
models = [1]
duration = 4.0
[vary]
"abutments.gap" = { linear = ["0.2 in", "2 in"], points = 2 }
"abutments.restitution" = { linear = [0.2, 1.0], points = 2 }
)", "s.toml", kExampleDir);
  st::SensitivityOptions o;
  o.samples = 64;
  const auto d = st::sensitivity_design(s, o);
  const std::string csv = st::run_study(d.spec, {});
  const auto f = st::design_outputs(d, o, csv);
  const auto ix = st::sobol_indices(f, 2, 64, 200);
  EXPECT_EQ(ix.factors[1].first_order, 0.0);
  EXPECT_EQ(ix.factors[1].total, 0.0);
  EXPECT_EQ(ix.factors[1].total_high, 0.0);
  EXPECT_GT(ix.factors[0].total, 0.9);
  EXPECT_GT(ix.variance, 0.0);
  const std::string text = st::sensitivity_csv(d, ix);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "parameter,first_order,total,first_order_low,first_order_high,total_low,total_high");
}

}  // namespace
