// Lognormal fragility by binomial maximum likelihood (include/bridgepound/fragility/fragility.hpp):
// the curve recovered from exact-probability stripes, the maximum found independently by
// nested Brent searches of the likelihood, standard errors that halve with four times the
// analyses, and every stripe set without a finite fit refused.

#include <boost/math/tools/minima.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/fragility/fragility.hpp"
#include "support.hpp"

namespace {

namespace fr = bridgepound::fragility;

double phi(double e) { return 0.5 * std::erfc(-e / std::numbers::sqrt2); }

std::vector<fr::Stripe> stripes() {
  return {{0.1, 20, 0}, {0.2, 20, 1}, {0.3, 20, 4}, {0.4, 20, 9}, {0.5, 20, 12}, {0.6, 20, 15}, {0.8, 20, 19},
          {1.0, 20, 20}};
}

TEST(Fragility, RecoversTheCurveFromStripesAtItsOwnProbabilities) {
  const double theta = 0.62, beta = 0.45;
  std::vector<fr::Stripe> s;
  for (double x = 0.2; x < 1.6; x += 0.1) {
    const long n = 1000000;
    s.push_back({x, n, std::lround(n * phi(std::log(x / theta) / beta))});
  }
  const auto f = fr::fit_lognormal(s);
  EXPECT_NEAR(f.theta, theta, 2e-5 * theta);
  EXPECT_NEAR(f.beta, beta, 2e-5 * beta);
  EXPECT_LT(f.iterations, 30);
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_NEAR(f.fitted[i], fr::probability(f, s[i].intensity), 1e-15);
}

TEST(Fragility, TheMaximumIsTheLikelihoodsByAnIndependentSearch) {
  // Nested Brent searches (beta outside, ln theta inside) of the same binomial likelihood.
  const auto s = stripes();
  auto nll = [&](double ln_theta, double beta) {
    double l = 0.0;
    for (const auto& x : s) {
      const double p = phi((std::log(x.intensity) - ln_theta) / beta);
      if (x.failures > 0) l -= x.failures * std::log(p);
      if (x.count > x.failures) l -= (x.count - x.failures) * std::log(1.0 - p);
    }
    return l;
  };
  double best_ln_theta = 0.0;
  auto profile = [&](double beta) {
    const auto r = boost::math::tools::brent_find_minima([&](double lt) { return nll(lt, beta); }, std::log(0.1),
                                                         std::log(1.0), 52);
    best_ln_theta = r.first;
    return r.second;
  };
  const auto rb = boost::math::tools::brent_find_minima(profile, 0.05, 2.0, 52);
  profile(rb.first);
  const auto f = fr::fit_lognormal(s);
  BP_MEASURED("fragility of 8 stripes: theta %.12f (search %.12f), beta %.12f (search %.12f)", f.theta,
              std::exp(best_ln_theta), f.beta, rb.first);
  EXPECT_NEAR(std::log(f.theta), best_ln_theta, 1e-6);
  EXPECT_NEAR(f.beta, rb.first, 1e-6);
}

TEST(Fragility, StandardErrorsHalveWithFourTimesTheAnalyses) {
  // The same fractions from four times the analyses: the same fit, the Fisher information
  // four times as large.
  auto s4 = stripes();
  for (auto& x : s4) x.count *= 4, x.failures *= 4;
  const auto f = fr::fit_lognormal(stripes()), f4 = fr::fit_lognormal(s4);
  EXPECT_NEAR(f4.theta, f.theta, 1e-12 * f.theta);
  EXPECT_NEAR(f4.beta, f.beta, 1e-12 * f.beta);
  EXPECT_NEAR(f4.se_ln_theta, 0.5 * f.se_ln_theta, 1e-9 * f.se_ln_theta);
  EXPECT_NEAR(f4.se_beta, 0.5 * f.se_beta, 1e-9 * f.se_beta);
  EXPECT_GT(f.se_beta, 0.0);
}

TEST(Fragility, StripesWithoutAFiniteFitAreRefused) {
  using S = std::vector<fr::Stripe>;
  const S none = {{0.1, 10, 0}, {0.5, 10, 0}}, all = {{0.1, 10, 10}, {0.5, 10, 10}};
  const S separated = {{0.1, 10, 0}, {0.2, 10, 0}, {0.5, 10, 10}}, one = {{0.3, 10, 4}};
  const S falling = {{0.1, 10, 8}, {0.3, 10, 5}, {0.5, 10, 2}}, bad = {{-1.0, 10, 2}, {0.5, 10, 5}};
  // Failures only in the middle (found by fuzz_stripes, finding F1): the best curve is flat.
  const S middle = {{5.0, 10, 0}, {0.2, 10, 0}, {1.0, 10, 2}};
  for (const S& s : {none, all, separated, one, falling, bad, middle})
    EXPECT_THROW(fr::fit_lognormal(s, "stripes.csv"), bridgepound::InputError) << s.size() << " stripes";
}

TEST(Fragility, TheStripesFileIsReadWithItsErrorsNamingTheLine) {
  const auto s = fr::parse_stripes("intensity,count,failures\n# a comment\n0.1, 10, 0\n0.2\t10\t3\n\n", "f.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].failures, 3);
  for (const char* text : {"0.1,10\n", "0.1,10,11\n", "0.1,0,0\n", "x,10,1\n", "0.1,10,1.5\n", "-0.1,10,1\n", "\n"}) {
    try {
      fr::parse_stripes(text, "f.csv");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const bridgepound::InputError& e) {
      EXPECT_EQ(e.info().file, "f.csv");
    }
  }
  try {
    fr::parse_stripes("0.1,10,1\n0.2,10,x\n", "f.csv");
    ADD_FAILURE();
  } catch (const bridgepound::InputError& e) {
    EXPECT_EQ(e.info().line, 2);
  }
}

}  // namespace
