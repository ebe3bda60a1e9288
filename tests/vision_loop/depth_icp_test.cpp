// vision_orb's depth fallback (plugins/vision_orb/depth_icp.*): point-to-plane ICP between two
// depth images ray-cast in closed form from a room of planes, with known motion.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "depth_icp.hpp"

namespace wisp::vision {
namespace {

const CameraIntrinsics kK{525, 525, 319.5, 239.5, 640, 480};

// Depth (CV_32F metres) seen by a camera at T_wc (optical frame) inside the axis-aligned box
// [lo, hi]; an infinite extent (corridor) along an axis leaves those rays without depth.
cv::Mat render_room(const Eigen::Isometry3d& T_wc, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  cv::Mat d(kK.height, kK.width, CV_32F, cv::Scalar(0));
  for (int v = 0; v < kK.height; ++v) {
    for (int u = 0; u < kK.width; ++u) {
      const Eigen::Vector3d ray_c((u - kK.cx) / kK.fx, (v - kK.cy) / kK.fy, 1.0);
      const Eigen::Vector3d o = T_wc.translation(), r = T_wc.rotation() * ray_c;
      double t = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (std::abs(r[a]) < 1e-12) continue;
        const double bound = r[a] > 0 ? hi[a] : lo[a];
        if (std::isfinite(bound)) t = std::min(t, (bound - o[a]) / r[a]);
      }
      if (std::isfinite(t) && t > 0 && t < 8) d.at<float>(v, u) = static_cast<float>(t);  // z = t
    }
  }
  return d;
}

Eigen::Isometry3d motion(double tx, double ty, double tz, double yaw_deg, double pitch_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(pitch_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(tx, ty, tz);
  return T;
}

double angle_deg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180 / M_PI; }

TEST(DepthIcp, RecoversTheMotionBetweenTwoViewsOfARoom) {
  const Eigen::Vector3d lo(-2, -1.2, -1), hi(1.5, 1.0, 4.5);
  const Eigen::Isometry3d T_w1 = motion(0.1, 0, 0, 10, 0);
  const Eigen::Isometry3d truth = motion(0.04, -0.01, 0.06, 3, 1);  // 1 <- 2
  const cv::Mat d1 = render_room(T_w1, lo, hi), d2 = render_room(T_w1 * truth, lo, hi);
  const DepthIcpResult r = align_depth(d1, d2, kK, Eigen::Isometry3d::Identity(),
                                       Matrix6d::Identity() * 1e-6, DepthIcpOptions{});
  ASSERT_TRUE(r.ok);
  EXPECT_LT((r.motion.translation() - truth.translation()).norm(), 0.002);
  EXPECT_LT(angle_deg(r.motion.rotation().transpose() * truth.rotation()), 0.05);
  EXPECT_GT(r.min_eigenvalue, 1e3);  // six walls: every direction constrained
}

TEST(DepthIcp, APlainCorridorLeavesItsAxisToTheGuess) {
  // Walls, floor and ceiling, no end within range: the geometry says nothing about motion
  // along the corridor (z), so that component stays where the prior puts it.
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d lo(-1.2, -1.0, -inf), hi(1.2, 1.0, inf);
  const Eigen::Isometry3d truth = motion(0.02, 0, 0.05, 2, 0);
  const cv::Mat d1 = render_room(Eigen::Isometry3d::Identity(), lo, hi), d2 = render_room(truth, lo, hi);
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.translation().z() = 0.03;  // constant velocity says 3 cm
  const Matrix6d prior = Matrix6d::Identity() * 100.0;  // 10 cm, 0.1 rad
  const DepthIcpResult r = align_depth(d1, d2, kK, guess, prior, DepthIcpOptions{});
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.motion.translation().x(), 0.02, 0.002);
  EXPECT_LT(angle_deg(r.motion.rotation().transpose() * truth.rotation()), 0.05);
  EXPECT_NEAR(r.motion.translation().z(), 0.03, 0.005);  // not the true 0.05
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(r.information);
  EXPECT_GT(std::abs(es.eigenvectors().col(0)(2)), 0.99);  // the free direction is the axis
  EXPECT_LT(es.eigenvalues()(0), 1e-3 * es.eigenvalues()(1));
}

TEST(DepthIcp, EmptyOrMismatchedDepthGivesNoResult) {
  const cv::Mat empty(kK.height, kK.width, CV_32F, cv::Scalar(0));
  const cv::Mat wrong(kK.height, kK.width, CV_16U, cv::Scalar(1000));
  EXPECT_FALSE(align_depth(empty, empty, kK, Eigen::Isometry3d::Identity(), Matrix6d::Identity(), {}).ok);
  EXPECT_FALSE(align_depth(wrong, wrong, kK, Eigen::Isometry3d::Identity(), Matrix6d::Identity(), {}).ok);
}

}  // namespace
}  // namespace wisp::vision
