// The reprojection factors of wisp/residuals/reprojection.hpp: zero at the true projection,
// autodiff Jacobians equal to central differences at random poses and points, and a point
// behind the camera is refused.
#include <random>

#include <ceres/autodiff_cost_function.h>
#include <ceres/numeric_diff_cost_function.h>
#include <gtest/gtest.h>

#include "wisp/residuals/reprojection.hpp"

namespace wisp {
namespace {

template <typename Functor, int kR>
void expect_match(const Functor& f, double* t, double* q, double* p) {
  ceres::AutoDiffCostFunction<Functor, kR, 3, 4, 3> ad(new Functor(f));
  ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, kR, 3, 4, 3> nd(new Functor(f));
  const double* params[3] = {t, q, p};
  double ra[kR], rn[kR], ja[3][kR * 4], jn[3][kR * 4];
  double* jap[3] = {ja[0], ja[1], ja[2]};
  double* jnp[3] = {jn[0], jn[1], jn[2]};
  ASSERT_TRUE(ad.Evaluate(params, ra, jap));
  ASSERT_TRUE(nd.Evaluate(params, rn, jnp));
  const int sizes[3] = {3, 4, 3};
  for (int b = 0; b < 3; ++b)
    for (int k = 0; k < kR * sizes[b]; ++k)
      EXPECT_NEAR(ja[b][k], jn[b][k], 1e-5 * (1 + std::abs(jn[b][k]))) << b << " " << k;
}

TEST(ReprojectionResidual, ZeroAtTheProjectionAndJacobiansMatchNumeric) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const PinholeModel k{585, 585, 320, 240};
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Quaterniond q(Eigen::AngleAxisd(0.5 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
    Eigen::Vector3d t(u(rng), u(rng), u(rng));
    const Eigen::Vector3d pc(u(rng), u(rng), 1.5 + u(rng));  // in front of the camera
    Eigen::Vector3d pw = q * pc + t;
    const double uo = k.fx * pc.x() / pc.z() + k.cx, vo = k.fy * pc.y() / pc.z() + k.cy;
    double qa[4] = {q.x(), q.y(), q.z(), q.w()};
    double ta[3] = {t.x(), t.y(), t.z()}, pa[3] = {pw.x(), pw.y(), pw.z()};
    double r[3];
    ASSERT_TRUE(ReprojectionResidual(k, uo, vo, 1.0)(ta, qa, pa, r));
    EXPECT_NEAR(r[0], 0, 1e-9);
    EXPECT_NEAR(r[1], 0, 1e-9);
    const RgbdReprojectionResidual rgbd(k, uo, vo, pc.z(), 46.8, 1.0);
    ASSERT_TRUE(rgbd(ta, qa, pa, r));
    EXPECT_NEAR(r[2], 0, 1e-9);
    expect_match<ReprojectionResidual, 2>(ReprojectionResidual(k, uo + 3, vo - 2, 1.5), ta, qa, pa);
    expect_match<RgbdReprojectionResidual, 3>(RgbdReprojectionResidual(k, uo + 1, vo, pc.z() + 0.1, 46.8, 2.0), ta, qa, pa);
  }
}

TEST(ReprojectionResidual, PointBehindTheCameraIsRefused) {
  const PinholeModel k{585, 585, 320, 240};
  double t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, p[3] = {0.1, 0.2, -1.0}, r[2];
  EXPECT_FALSE(ReprojectionResidual(k, 320, 240, 1.0)(t, q, p, r));
}

}  // namespace
}  // namespace wisp
