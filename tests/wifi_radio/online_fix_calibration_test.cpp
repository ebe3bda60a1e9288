// The online fix calibration on innovations drawn here with a known spread and correlation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "online_fix_calibration.hpp"

namespace wisp::wifi {
namespace {

TEST(OnlineFixCalibration, RecoversHowMuchTooSmallTheFixesCovarianceIs) {
  OnlineFixCalibration c;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 3.0);  // true σ 3 m per axis
  const Eigen::Matrix2d information = Eigen::Matrix2d::Identity();  // claims σ 1 m
  for (int i = 0; i < 2000; ++i)
    c.add(Eigen::Vector2d(n(rng), n(rng)), information, Eigen::Vector2d::Zero());
  EXPECT_NEAR(c.inflation(), 9.0, 0.9);
  EXPECT_NEAR(c.correlation_factor(), 1.0, 0.15);  // independent draws
}

TEST(OnlineFixCalibration, CorrelatedInnovationsCountAsFewerIndependentFixes) {
  OnlineFixCalibration c;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const double rho = 0.8;  // AR(1): integrated autocorrelation (1 + ρ) / (1 − ρ) = 9
  Eigen::Vector2d e = Eigen::Vector2d::Zero();
  for (int i = 0; i < 20000; ++i) {
    e = rho * e + std::sqrt(1 - rho * rho) * Eigen::Vector2d(n(rng), n(rng));
    c.add(e, Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  }
  // The lag sum runs until the sample autocorrelation first drops to 0.
  EXPECT_NEAR(c.correlation_factor(), 9.0, 1.0);
  EXPECT_NEAR(c.inflation(), 1.0, 0.15);
}

TEST(OnlineFixCalibration, TrustsNothingBeforeItsMinimumAndNeverShrinks) {
  OnlineFixCalibrationOptions o;
  o.min_fixes = 10;
  OnlineFixCalibration c(o);
  for (int i = 0; i < 9; ++i)
    c.add(Eigen::Vector2d(50, 0), Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  EXPECT_FALSE(c.ready());
  EXPECT_EQ(c.inflation(), 1.0);
  // Fixes better than they claim: the covariance is kept, not shrunk.
  OnlineFixCalibration tight(o);
  for (int i = 0; i < 50; ++i)
    tight.add(Eigen::Vector2d(0.01 * (i % 3), 0), Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  EXPECT_TRUE(tight.ready());
  EXPECT_EQ(tight.inflation(), 1.0);
}

}  // namespace
}  // namespace wisp::wifi
