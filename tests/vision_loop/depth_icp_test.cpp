// vision_orb's depth fallback (plugins/vision_orb/depth_icp.*): point-to-plane ICP between two
// depth images ray-cast in closed form from a room of planes, with known motion.
#include <gtest/gtest.h>

#include <cstdio>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>

#include "depth_icp.hpp"

namespace wisp::vision {
namespace {

const CameraIntrinsics kK{525, 525, 319.5, 239.5, 640, 480};
constexpr double kChi2Quantile99OneDof = 6.635;
// A quarter of kK's resolution: the calibration needs many pairs of views.
const CameraIntrinsics kSmall{131.25, 131.25, 79.5, 59.5, 160, 120};

// Depth (CV_32F metres) seen by a camera at T_wc (optical frame) inside the axis-aligned box
// [lo, hi]; an infinite extent (corridor) along an axis leaves those rays without depth.
cv::Mat render_room(const Eigen::Isometry3d& T_wc, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                    const CameraIntrinsics& K = kK) {
  cv::Mat d(K.height, K.width, CV_32F, cv::Scalar(0));
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d ray_c((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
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

// The depth with the noise ICP assumes, sigma(z) = a + b z^2 per pixel, independent.
cv::Mat noisy(const cv::Mat& d, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0, 1);
  const DepthIcpOptions o;
  cv::Mat out = d.clone();
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) {
      float& z = out.at<float>(v, u);
      if (z > 0) z += static_cast<float>((o.sigma_a_m + o.sigma_b * z * z) * n01(rng));
    }
  return out;
}

// A random small motion: N(0, 2 cm) per axis, N(0, 1 degree) per rotation.
Eigen::Isometry3d random_motion(std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0, 1);
  return motion(0.02 * n01(rng), 0.02 * n01(rng), 0.02 * n01(rng), n01(rng), n01(rng));
}

// Calibrated on pairs of views with known motion (the reference exact), then the NEES of
// ICP's motion under the calibrated information on new pairs.
struct Calibrated {
  IcpInflation inflation;
  double nees_mean = 0, nees_raw_mean = 0;  ///< over the pairs ICP aligned
  int dof = 0, ok = 0;
};

Calibrated calibrate_in_room(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                             const DepthIcpOptions& o, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0, 1);
  const Matrix6d exact = Matrix6d::Identity() * 1e-14;
  IcpCalibration cal(30);
  const auto view = [&]() { return motion(0.3 * n01(rng), 0.1 * n01(rng), 0.3 * n01(rng), 5 * n01(rng), 0); };
  const auto pair = [&](const Eigen::Isometry3d& truth) {
    const Eigen::Isometry3d T_w1 = view();
    return std::pair{noisy(render_room(T_w1, lo, hi, kSmall), rng),
                     noisy(render_room(T_w1 * truth, lo, hi, kSmall), rng)};
  };
  const Matrix6d none = Matrix6d::Identity() * 1e-6;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d truth = random_motion(rng);
    const auto [d1, d2] = pair(truth);
    cal.add(align_depth(d1, d2, kSmall, Eigen::Isometry3d::Identity(), none, o), truth, exact);
  }
  Calibrated out;
  out.inflation = cal.inflation();
  const int pairs = 30;
  int raw_ok = 0;
  for (int i = 0; i < pairs; ++i) {
    const Eigen::Isometry3d truth = random_motion(rng);
    const auto [d1, d2] = pair(truth);
    const DepthIcpResult r = align_depth(d1, d2, kSmall, Eigen::Isometry3d::Identity(), none, o, &out.inflation);
    const DepthIcpResult raw = align_depth(d1, d2, kSmall, Eigen::Isometry3d::Identity(), none, o);
    if (!r.ok) continue;
    ++out.ok;
    const Vector6d e = right_difference(truth, r.motion);
    out.nees_mean += e.dot(r.information * e);
    if (raw.ok) {
      const Vector6d e_raw = right_difference(truth, raw.motion);
      out.nees_raw_mean += e_raw.dot(raw.information * e_raw);
      ++raw_ok;
    }
    const Eigen::SelfAdjointEigenSolver<Matrix6d> es(r.information, Eigen::EigenvaluesOnly);
    int dof = 0;
    for (int k = 0; k < 6; ++k) dof += es.eigenvalues()(k) > 1e-9 * es.eigenvalues()(5);
    out.dof = std::max(out.dof, dof);
  }
  out.nees_mean /= std::max(1, out.ok);
  out.nees_raw_mean /= std::max(1, raw_ok);
  return out;
}

TEST(DepthIcpCalibration, MakesAClosedRoomsMotionConsistent) {
  // Six walls: every direction constrained. The depth is smoothed, so the residuals do not
  // carry the per-pixel noise JᵀJ assumes (here it understates: NEES below 1); calibrated,
  // the NEES of ICP's motion comes to its degrees of freedom.
  const Calibrated c = calibrate_in_room({-2, -1.2, -1}, {1.5, 1.0, 4.5}, DepthIcpOptions{}, 7);
  std::printf("room: NEES %.2f (raw %.2f), dof %d\n", c.nees_mean, c.nees_raw_mean, c.dof);
  ASSERT_TRUE(c.inflation.ready());
  EXPECT_EQ(c.ok, 30);
  EXPECT_EQ(c.dof, 6);
  EXPECT_GT(c.nees_mean, 6 / 2.5);
  EXPECT_LT(c.nees_mean, 6 * 2.5);
}

// The information about one direction of H when the others are unknown (Schur complement).
double marginal_information(const Matrix6d& H, int i) {
  Eigen::Matrix<double, 5, 5> Hoo;
  Eigen::Matrix<double, 5, 1> Hoi;
  for (int r = 0, rr = 0; r < 6; ++r) {
    if (r == i) continue;
    Hoi(rr) = H(r, i);
    for (int c = 0, cc = 0; c < 6; ++c)
      if (c != i) Hoo(rr, cc++) = H(r, c);
    ++rr;
  }
  return H(i, i) - Hoi.dot(Hoo.completeOrthogonalDecomposition().solve(Hoi));
}

TEST(DepthIcpCalibration, CutsTheInformationNoiseMakesAlongAPlainCorridor) {
  // Walls, floor and ceiling, no end, normals from the raw noisy depth and no fixed cut: the
  // noise tilts the normals and JᵀJ states information along the axis that the geometry does
  // not have. ICP from rest does not find motion along it, so the calibration measures it as
  // such: the axis is stated no better than its error, the other directions stay consistent.
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d lo(-1.2, -1.0, -inf), hi(1.2, 1.0, inf);
  DepthIcpOptions o;
  o.smooth_sigma_px = 0;
  o.degenerate_ratio = 0;
  o.stride = 2;  // enough points at kSmall's resolution
  const Calibrated c = calibrate_in_room(lo, hi, o, 11);
  ASSERT_TRUE(c.inflation.ready());
  EXPECT_GE(c.ok, 25);
  std::mt19937_64 rng(3);
  const Eigen::Isometry3d truth = motion(0.01, 0, 0.04, 1, 0);  // 4 cm along the axis
  const cv::Mat d1 = noisy(render_room(Eigen::Isometry3d::Identity(), lo, hi, kSmall), rng);
  const cv::Mat d2 = noisy(render_room(truth, lo, hi, kSmall), rng);
  const Matrix6d prior = Matrix6d::Identity() * 100.0;  // 10 cm, 0.1 rad about the guess: at rest
  const DepthIcpResult r = align_depth(d1, d2, kSmall, Eigen::Isometry3d::Identity(), prior, o, &c.inflation);
  const DepthIcpResult raw = align_depth(d1, d2, kSmall, Eigen::Isometry3d::Identity(), prior, o);
  ASSERT_TRUE(r.ok && raw.ok);
  const double axis = marginal_information(r.information, 2);
  const double axis_raw = marginal_information(raw.information, 2);
  std::printf("corridor: axis inflation by decade %g %g %g %g %g, axis information %g (raw %g) "
              "1/m^2, NEES %.2f (raw %.2f), axis motion %.4f m\n",
              c.inflation.k[IcpInflation::bin(2, 0)], c.inflation.k[IcpInflation::bin(2, 1)],
              c.inflation.k[IcpInflation::bin(2, 2)], c.inflation.k[IcpInflation::bin(2, 3)],
              c.inflation.k[IcpInflation::bin(2, 4)], axis, axis_raw, c.nees_mean,
              c.nees_raw_mean, r.motion.translation().z());
  EXPECT_GT(axis_raw * 0.04 * 0.04, kChi2Quantile99OneDof);  // uncalibrated: 4 cm far outside
  EXPECT_LT(axis * 0.04 * 0.04, kChi2Quantile99OneDof);      // calibrated: within 99 %
  EXPECT_NEAR(r.motion.translation().x(), 0.01, 0.002);
  EXPECT_LT(angle_deg(r.motion.rotation().transpose() * truth.rotation()), 0.05);
  EXPECT_GT(c.nees_mean, 5 / 2.5);
  EXPECT_LT(c.nees_mean, 6 * 2.5);
}

TEST(DepthIcp, EmptyOrMismatchedDepthGivesNoResult) {
  const cv::Mat empty(kK.height, kK.width, CV_32F, cv::Scalar(0));
  const cv::Mat wrong(kK.height, kK.width, CV_16U, cv::Scalar(1000));
  EXPECT_FALSE(align_depth(empty, empty, kK, Eigen::Isometry3d::Identity(), Matrix6d::Identity(), {}).ok);
  EXPECT_FALSE(align_depth(wrong, wrong, kK, Eigen::Isometry3d::Identity(), Matrix6d::Identity(), {}).ok);
}

}  // namespace
}  // namespace wisp::vision
