#include <gtest/gtest.h>

#include <cmath>

#include "mapstation/evaluation/error_statistics.hpp"

using mapstation::evaluation::ErrorStatistics;

TEST(ErrorStatistics, OddCountMatchesHandComputedValues) {
  const ErrorStatistics s = ErrorStatistics::of({3.0, 1.0, 2.0, 6.0, 4.0});
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 3.2);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 6.0);
  EXPECT_DOUBLE_EQ(s.sse, 66.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(66.0 / 5.0));
  // Population variance: mean of squared deviations = 66/5 - 3.2^2 = 2.96.
  EXPECT_NEAR(s.std_dev, std::sqrt(2.96), 1e-12);
}

TEST(ErrorStatistics, EvenCountAveragesTheTwoMiddleValues) {
  const ErrorStatistics s = ErrorStatistics::of({10.0, 1.0, 4.0, 2.0});
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  const ErrorStatistics repeated = ErrorStatistics::of({5.0, 5.0, 1.0, 9.0});
  EXPECT_DOUBLE_EQ(repeated.median, 5.0);
}

TEST(ErrorStatistics, EmptyListIsAllZero) {
  const ErrorStatistics s = ErrorStatistics::of({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.rmse, 0.0);
  EXPECT_EQ(s.max, 0.0);
}
