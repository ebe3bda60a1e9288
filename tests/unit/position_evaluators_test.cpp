// core's position evaluators (wisp/evaluators/): the truth stream a front end keeps for
// scoring, the fit into the truth's frame, position errors and their statistics.
// Hand-computed answers.
#include <gtest/gtest.h>

#include <cmath>

#include "wisp/evaluators/planar_truth.hpp"
#include "wisp/evaluators/position_errors.hpp"
#include "wisp/evaluators/truth_frame.hpp"

namespace wisp {
namespace {

Pose3 at(double x, double y, double yaw = 0) {
  return Pose3(Eigen::Vector3d(x, y, 0), Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
}

PlanarTruth line_truth(double max_dt, TimeTie tie) {
  PlanarTruth truth(max_dt, tie);
  truth.add(0.0, at(0, 0));
  truth.add(1.0, at(1, 0));
  truth.add(2.0, at(2, 0));
  return truth;
}

TEST(PlanarTruth, AnswersNearestWithinMaxDt) {
  const PlanarTruth truth = line_truth(0.1, TimeTie::kLater);
  EXPECT_FALSE(truth.position_at(0.5));
  ASSERT_TRUE(truth.position_at(1.05));
  EXPECT_EQ(*truth.position_at(1.05), Eigen::Vector2d(1, 0));
  EXPECT_FALSE(truth.position_at(2.2));
  EXPECT_FALSE(PlanarTruth(0.1, TimeTie::kLater).position_at(0.0));
  EXPECT_TRUE(PlanarTruth(0.1, TimeTie::kLater).empty());
}

TEST(PlanarTruth, TieRuleChoosesTheNeighbour) {
  EXPECT_EQ(*line_truth(1.0, TimeTie::kLater).position_at(0.5), Eigen::Vector2d(1, 0));
  EXPECT_EQ(*line_truth(1.0, TimeTie::kEarlier).position_at(0.5), Eigen::Vector2d(0, 0));
}

TEST(PlanarTruth, PoseCarriesTheHeading) {
  PlanarTruth truth(0.1, TimeTie::kEarlier);
  truth.add(3.0, at(4, 5, M_PI / 2));
  const auto p = truth.pose_at(3.0);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->x, 4);
  EXPECT_EQ(p->y, 5);
  EXPECT_NEAR(p->theta, M_PI / 2, 1e-12);
  const Trajectory positions = truth.positions();
  ASSERT_EQ(positions.size(), 1u);
  EXPECT_EQ(positions[0].t, 3.0);
  EXPECT_EQ(positions[0].pose.t, Eigen::Vector3d(4, 5, 0));
  EXPECT_TRUE(positions[0].pose.q.isApprox(Eigen::Quaterniond::Identity()));
}

TEST(TruthFrame, IdentityUntilFitted) {
  const TruthFrame frame;
  EXPECT_FALSE(frame.aligned());
  EXPECT_EQ(frame.apply(Eigen::Vector2d(3, -1)), Eigen::Vector2d(3, -1));
  const Eigen::Matrix2d c = (Eigen::Matrix2d() << 2, 1, 1, 3).finished();
  EXPECT_EQ(frame.apply_covariance(c), c);
  // Fewer than 3 estimated poses: nothing to fit.
  EXPECT_FALSE(TruthFrame::fit(line_truth(0.1, TimeTie::kLater), Trajectory(2), 0.1).aligned());
}

TEST(TruthFrame, FitMovesEstimatesOntoTheTruth) {
  // A square walked in the truth's frame; the estimate is the same square shifted by (-3, -4).
  PlanarTruth truth(0.02, TimeTie::kLater);
  Trajectory estimated;
  const double corners[4][2] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  for (int i = 0; i < 4; ++i) {
    truth.add(i, at(corners[i][0], corners[i][1]));
    estimated.push_back({double(i), at(corners[i][0] - 3, corners[i][1] - 4)});
  }
  const TruthFrame frame = TruthFrame::fit(truth, estimated, 0.02);
  ASSERT_TRUE(frame.aligned());
  EXPECT_NEAR(frame.offset_m(), 5.0, 1e-9);
  EXPECT_TRUE(frame.apply(Eigen::Vector2d(-1, -4)).isApprox(Eigen::Vector2d(2, 0), 1e-9));
  const Eigen::Matrix2d c = (Eigen::Matrix2d() << 2, 1, 1, 3).finished();
  EXPECT_TRUE(frame.apply_covariance(c).isApprox(c, 1e-9));  // no rotation between them
}

TEST(PositionErrors, AgainstTheTruthNearestInTime) {
  const PlanarTruth truth = line_truth(0.1, TimeTie::kLater);
  const std::vector<StampedPosition2> positions{
      {0.0, Eigen::Vector2d(0, 1)}, {1.02, Eigen::Vector2d(1, 0)}, {5.0, Eigen::Vector2d(9, 9)}};
  EXPECT_EQ(position_errors(truth, TruthFrame(), positions), (std::vector<double>{1.0, 0.0}));
}

TEST(PositionErrors, StatisticsOfTheErrors) {
  Metrics m;
  put_position_error_stats("fix", {4.0, 3.0}, m);
  EXPECT_EQ(m.at("fix_count"), 2);
  EXPECT_DOUBLE_EQ(m.at("fix_rmse_m"), std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(m.at("fix_mean_m"), 3.5);
  EXPECT_DOUBLE_EQ(m.at("fix_median_m"), 3.5);
  EXPECT_DOUBLE_EQ(m.at("fix_std_m"), 0.5);
  EXPECT_EQ(m.at("fix_min_m"), 3.0);
  EXPECT_EQ(m.at("fix_max_m"), 4.0);
  EXPECT_EQ(m.size(), 7u);
  Metrics none;
  put_position_error_stats("fix", {}, none);
  EXPECT_EQ(none, (Metrics{{"fix_count", 0.0}}));
}

}  // namespace
}  // namespace wisp
