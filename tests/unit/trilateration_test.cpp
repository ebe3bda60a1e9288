// trilaterate(): exact answers from exact ranges, sensible answers from noisy ones, and a clear
// refusal (ok = false) when the anchors cannot fix the point.
#include "wisp/trilateration.hpp"

#include <random>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

namespace wisp {
namespace {

std::vector<double> ranges_to(const std::vector<Eigen::Vector3d>& anchors, const Eigen::Vector3d& p,
                              int dim) {
  std::vector<double> r;
  for (const Eigen::Vector3d& a : anchors) r.push_back((a - p).head(dim).norm());
  return r;
}

TEST(Trilateration, Exact2DWithThreeAnchors) {
  const std::vector<Eigen::Vector3d> anchors{{0, 0, 0}, {10, 0, 0}, {0, 8, 0}};
  const Eigen::Vector3d truth(3.2, 4.7, 0);
  const TrilaterationResult r = trilaterate(anchors, ranges_to(anchors, truth, 2), {1, 1, 1}, 2);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR((r.position - truth).norm(), 0.0, 1e-9);
  EXPECT_EQ(r.position.z(), 0.0);
  EXPECT_LT(r.rms_residual_m, 1e-9);
  EXPECT_GT(r.min_eigenvalue, 0.1);
  EXPECT_TRUE(r.covariance.allFinite());
  EXPECT_EQ(r.covariance(2, 2), 0.0);
}

TEST(Trilateration, Exact2DIgnoresHeightsOfAnchors) {
  // z of the anchors is ignored in 2-D: only horizontal ranges matter.
  const std::vector<Eigen::Vector3d> anchors{{0, 0, 5}, {6, 1, -2}, {2, 7, 1}, {-3, 4, 0}};
  const Eigen::Vector3d truth(-1.5, 2.5, 0);
  const TrilaterationResult r = trilaterate(anchors, ranges_to(anchors, truth, 2), {}, 2);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR((r.position - truth).norm(), 0.0, 1e-9);
}

TEST(Trilateration, Exact3D) {
  const std::vector<Eigen::Vector3d> anchors{{0, 0, 0}, {8, 0, 0.5}, {0, 9, 1},
                                             {4, 4, 3}, {7, 8, 2.5}, {1, 6, 0.2}};
  const Eigen::Vector3d truth(2.5, 3.5, 1.25);
  const TrilaterationResult r =
      trilaterate(anchors, ranges_to(anchors, truth, 3), std::vector<double>(6, 0.1), 3);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR((r.position - truth).norm(), 0.0, 1e-9);
  EXPECT_TRUE(r.covariance.allFinite());
}

TEST(Trilateration, NoisyRangesGiveAnAnswerWithinItsCovariance) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::uniform_real_distribution<double> u(-10, 10);
  std::vector<Eigen::Vector3d> anchors;
  for (int i = 0; i < 12; ++i) anchors.emplace_back(u(rng), u(rng), 0);
  const Eigen::Vector3d truth(1, -2, 0);
  std::vector<double> r = ranges_to(anchors, truth, 2);
  for (double& x : r) x += noise(rng);
  const TrilaterationResult res = trilaterate(anchors, r, std::vector<double>(12, 0.1), 2);
  ASSERT_TRUE(res.ok);
  const Eigen::Vector2d e = (res.position - truth).head<2>();
  const double mahalanobis = e.transpose() * res.covariance.topLeftCorner<2, 2>().inverse() * e;
  EXPECT_LT(mahalanobis, 13.8);  // chi-square(2) at 99.9 %
  EXPECT_LT(e.norm(), 0.3);
  EXPECT_NEAR(res.rms_residual_m, 0.1, 0.06);
}

TEST(Trilateration, CollinearAnchorsAreRefusedButKeepTheAlongLineCoordinate) {
  const std::vector<Eigen::Vector3d> anchors{{0, 0, 0}, {2, 0, 0}, {4, 0, 0}, {6, 0, 0}};
  const Eigen::Vector3d truth(3, 4, 0);
  const TrilaterationResult r = trilaterate(anchors, ranges_to(anchors, truth, 2), {}, 2);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.position.allFinite());
  EXPECT_NEAR(r.position.x(), 3.0, 1e-6);  // the mirror ambiguity leaves only y unknown
}

TEST(Trilateration, CoplanarAnchorsAreRefusedIn3D) {
  const std::vector<Eigen::Vector3d> anchors{{0, 0, 1}, {5, 0, 1}, {0, 5, 1}, {5, 5, 1}, {2, 3, 1}};
  const Eigen::Vector3d truth(1, 2, 3);
  const TrilaterationResult r = trilaterate(anchors, ranges_to(anchors, truth, 3), {}, 3);
  EXPECT_FALSE(r.ok);
}

TEST(Trilateration, TooFewAnchorsOrBadInputAreRefused) {
  const std::vector<Eigen::Vector3d> two{{0, 0, 0}, {4, 1, 0}};
  EXPECT_FALSE(trilaterate(two, {2, 3}, {}, 2).ok);
  const std::vector<Eigen::Vector3d> three{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
  EXPECT_FALSE(trilaterate(three, {1, 2, 3}, {}, 3).ok);  // 3-D needs four
  EXPECT_FALSE(trilaterate(three, {1, 2}, {}, 2).ok);     // size mismatch
  EXPECT_FALSE(trilaterate(three, {1, 2, 3}, {}, 4).ok);  // bad dimension
  EXPECT_FALSE(trilaterate({}, {}, {}, 2).ok);
}

}  // namespace
}  // namespace wisp
