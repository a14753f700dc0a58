// The shared robust kernels: each kernel's cost and weight pinned at values worked out by hand
// (scale 0.5, c^2 = 0.25), the weight checked as the cost's derivative, and the names.
#include "mapstation/geometry/robust_kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using mapstation::geometry::RobustKernelType;
using mapstation::geometry::robustKernelFromName;
using mapstation::geometry::robustKernelName;
using mapstation::geometry::robustRho;
using mapstation::geometry::robustWeight;

constexpr RobustKernelType kAll[] = {RobustKernelType::None, RobustKernelType::Huber, RobustKernelType::Cauchy,
                                     RobustKernelType::Tukey, RobustKernelType::GemanMcClure};

TEST(RobustKernel, CostsArePinned) {
  // s = 0.0625 (r = c / 2) and s = 1 (r = 2c), c = 0.5.
  EXPECT_DOUBLE_EQ(robustRho(RobustKernelType::None, 0.5, 0.0625), 0.0625);
  EXPECT_DOUBLE_EQ(robustRho(RobustKernelType::None, 0.5, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(robustRho(RobustKernelType::Huber, 0.5, 0.0625), 0.0625);
  EXPECT_DOUBLE_EQ(robustRho(RobustKernelType::Huber, 0.5, 1.0), 0.75);  // 2 * 0.5 * 1 - 0.25
  EXPECT_DOUBLE_EQ(robustRho(RobustKernelType::Cauchy, 0.5, 0.0625), 0.25 * std::log(1.25));
  EXPECT_DOUBLE_EQ(robustRho(RobustKernelType::Cauchy, 0.5, 1.0), 0.25 * std::log(5.0));
  EXPECT_DOUBLE_EQ(robustRho(RobustKernelType::Tukey, 0.5, 0.0625), 0.25 / 3.0 * (1.0 - 0.75 * 0.75 * 0.75));
  EXPECT_DOUBLE_EQ(robustRho(RobustKernelType::Tukey, 0.5, 1.0), 0.25 / 3.0);  // the plateau
  EXPECT_DOUBLE_EQ(robustRho(RobustKernelType::GemanMcClure, 0.5, 0.0625), 0.25 * 0.0625 / 0.3125);
  EXPECT_DOUBLE_EQ(robustRho(RobustKernelType::GemanMcClure, 0.5, 1.0), 0.2);  // 0.25 / 1.25
}

TEST(RobustKernel, WeightsArePinned) {
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::None, 0.5, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::Huber, 0.5, 0.0625), 1.0);
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::Huber, 0.5, 1.0), 0.5);  // c / r
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::Cauchy, 0.5, 0.0625), 0.8);
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::Cauchy, 0.5, 1.0), 0.2);
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::Tukey, 0.5, 0.0625), 0.5625);  // (1 - 1/4)^2
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::Tukey, 0.5, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::GemanMcClure, 0.5, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::GemanMcClure, 0.5, 0.25), 0.25);  // r = c
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::GemanMcClure, 0.5, 1.0), 0.0625 / 1.5625);
}

TEST(RobustKernel, WeightIsTheDerivativeOfTheCostAndSmallResidualsCostTheirSquare) {
  for (RobustKernelType type : kAll) {
    for (double s : {0.01, 0.05, 0.2, 0.3, 1.0, 5.0}) {
      const double h = 1e-7;
      const double derivative = (robustRho(type, 0.5, s + h) - robustRho(type, 0.5, s - h)) / (2 * h);
      EXPECT_NEAR(robustWeight(type, 0.5, s), derivative, 1e-5) << robustKernelName(type) << " s=" << s;
      EXPECT_LE(robustRho(type, 0.5, s), s + 1e-15) << robustKernelName(type);
    }
    EXPECT_NEAR(robustRho(type, 0.5, 1e-9), 1e-9, 1e-14) << robustKernelName(type);
    EXPECT_EQ(robustWeight(type, 0.5, 0.0), 1.0) << robustKernelName(type);
  }
}

TEST(RobustKernel, NamesRoundTrip) {
  for (RobustKernelType type : kAll) EXPECT_EQ(robustKernelFromName(robustKernelName(type)), type);
  EXPECT_STREQ(robustKernelName(RobustKernelType::GemanMcClure), "geman_mcclure");
  EXPECT_FALSE(robustKernelFromName("welsch"));
  EXPECT_FALSE(robustKernelFromName("Huber"));
}

}  // namespace
