// core::spread: the median, percentiles (linear between order statistics, Hyndman and Fan's
// type 7, as numpy's default) and log-standard deviation of a set of results.

#include <cmath>
#include <vector>

#include "bridgepound/core/statistics.hpp"
#include "support.hpp"

namespace {

TEST(Statistics, SpreadOfKnownValues) {
  // numpy.percentile([1, 2, 4, 8, 16], [16, 50, 84]) = 1.64, 4, 10.88; the logs are
  // 0, 1, 2, 3, 4 (x ln 2): their sample standard deviation sqrt(2.5) ln 2.
  const auto s = bridgepound::core::spread({16.0, 1.0, 8.0, 2.0, 4.0});
  EXPECT_EQ(s.count, 5);
  EXPECT_DOUBLE_EQ(s.median, 4.0);
  EXPECT_NEAR(s.p16, 1.64, 1e-14);
  EXPECT_NEAR(s.p84, 10.88, 1e-13);
  EXPECT_NEAR(s.log_std, std::sqrt(2.5) * std::log(2.0), 1e-15);
  const auto two = bridgepound::core::spread({3.0, 1.0});
  EXPECT_DOUBLE_EQ(two.median, 2.0);
  const auto one = bridgepound::core::spread({3.0});
  EXPECT_EQ(one.median, 3.0);
  EXPECT_TRUE(std::isnan(one.log_std));
  EXPECT_TRUE(std::isnan(bridgepound::core::spread({-1.0, 2.0}).log_std)) << "no log of a value <= 0";
}

}  // namespace
