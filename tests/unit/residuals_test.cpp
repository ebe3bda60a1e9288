// Every residual functor of wisp/residuals/: the Jacobian Ceres' automatic differentiation gets
// from it agrees with central numeric differences at random points, and the special cases its
// documentation promises hold (angle wrap, quaternion sign, rank-deficient whitening, a finite
// gradient where robot and landmark coincide).
#include <cmath>
#include <random>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <ceres/numeric_diff_cost_function.h>
#include <gtest/gtest.h>

#include "wisp/residuals/pose_fix2.hpp"
#include "wisp/residuals/pose_fix3.hpp"
#include "wisp/residuals/priors.hpp"
#include "wisp/residuals/range.hpp"
#include "wisp/residuals/relative_pose2.hpp"
#include "wisp/residuals/relative_pose3.hpp"
#include "wisp/residuals/rssi.hpp"
#include "wisp/residuals/whitening.hpp"

namespace wisp {
namespace {

using Blocks = std::vector<std::vector<double>>;

// Residuals and per-block Jacobians (row-major, residuals × block size) of a cost function.
struct Evaluation {
  std::vector<double> residuals;
  std::vector<std::vector<double>> jacobians;
};

Evaluation evaluate(const ceres::CostFunction& cost, const Blocks& blocks) {
  Evaluation e;
  const int nr = cost.num_residuals();
  e.residuals.resize(nr);
  std::vector<const double*> params;
  std::vector<double*> jac;
  e.jacobians.resize(blocks.size());
  for (size_t i = 0; i < blocks.size(); ++i) {
    params.push_back(blocks[i].data());
    e.jacobians[i].resize(nr * cost.parameter_block_sizes()[i]);
  }
  for (auto& j : e.jacobians) jac.push_back(j.data());
  EXPECT_TRUE(cost.Evaluate(params.data(), e.residuals.data(), jac.data()));
  return e;
}

// Autodiff against Ceres' central-difference NumericDiffCostFunction, in the ambient space.
template <typename Functor, int kResiduals, int... kSizes>
void expect_jacobians_match(const Functor& f, const Blocks& blocks, double tol = 1e-6) {
  ceres::AutoDiffCostFunction<Functor, kResiduals, kSizes...> autodiff(new Functor(f));
  ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, kResiduals, kSizes...> numeric(
      new Functor(f));
  const Evaluation a = evaluate(autodiff, blocks);
  const Evaluation n = evaluate(numeric, blocks);
  for (int k = 0; k < kResiduals; ++k) {
    ASSERT_TRUE(std::isfinite(a.residuals[k]));
    EXPECT_NEAR(a.residuals[k], n.residuals[k], 1e-12 * (1 + std::abs(n.residuals[k])));
  }
  for (size_t b = 0; b < blocks.size(); ++b) {
    for (size_t k = 0; k < a.jacobians[b].size(); ++k) {
      ASSERT_TRUE(std::isfinite(a.jacobians[b][k])) << "block " << b << " entry " << k;
      EXPECT_NEAR(a.jacobians[b][k], n.jacobians[b][k], tol * (1 + std::abs(n.jacobians[b][k])))
          << "block " << b << " entry " << k;
    }
  }
}

// d residual / d tangent of quaternion block `qi` under EigenQuaternionManifold: autodiff's
// ambient Jacobian times PlusJacobian, against central differences of r(Plus(q, δ)).
void expect_tangent_jacobian_matches(const ceres::CostFunction& cost, Blocks blocks, size_t qi,
                                     double tol = 1e-6) {
  const ceres::EigenQuaternionManifold manifold;
  const int nr = cost.num_residuals();
  const Evaluation a = evaluate(cost, blocks);
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus;
  ASSERT_TRUE(manifold.PlusJacobian(blocks[qi].data(), plus.data()));
  const Eigen::MatrixXd ambient =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>>(
          a.jacobians[qi].data(), nr, 4);
  const Eigen::MatrixXd tangent = ambient * plus;

  const double h = 1e-6;
  const std::vector<double> q0 = blocks[qi];
  for (int d = 0; d < 3; ++d) {
    double delta[3] = {0, 0, 0};
    std::vector<double> rp(nr), rm(nr);
    delta[d] = h;
    manifold.Plus(q0.data(), delta, blocks[qi].data());
    rp = evaluate(cost, blocks).residuals;
    delta[d] = -h;
    manifold.Plus(q0.data(), delta, blocks[qi].data());
    rm = evaluate(cost, blocks).residuals;
    blocks[qi] = q0;
    for (int k = 0; k < nr; ++k) {
      const double numeric = (rp[k] - rm[k]) / (2 * h);
      EXPECT_NEAR(tangent(k, d), numeric, tol * (1 + std::abs(numeric)))
          << "residual " << k << " tangent " << d;
    }
  }
}

class ResidualTest : public ::testing::Test {
 protected:
  std::mt19937 rng{20240611};
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  Pose2 random_pose2(double extent = 5) {
    return {uniform(-extent, extent), uniform(-extent, extent), uniform(-M_PI, M_PI)};
  }
  Eigen::Quaterniond random_quaternion() {
    Eigen::Quaterniond q(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    return q.normalized();
  }
  Pose3 random_pose3(double extent = 5) {
    return {Eigen::Vector3d(uniform(-extent, extent), uniform(-extent, extent),
                            uniform(-extent, extent)),
            random_quaternion()};
  }
  template <int N>
  Eigen::Matrix<double, N, N> random_sqrt_information() {
    Eigen::Matrix<double, N, N> a;
    for (int r = 0; r < N; ++r)
      for (int c = 0; c < N; ++c) a(r, c) = uniform(-1, 1);
    const Eigen::Matrix<double, N, N> info =
        a * a.transpose() + Eigen::Matrix<double, N, N>::Identity() * 0.5;
    return sqrt_information<N>(info);
  }
  static std::vector<double> block(const Pose2& p) { return {p.x, p.y, p.theta}; }
  static std::vector<double> t_block(const Pose3& p) { return {p.t.x(), p.t.y(), p.t.z()}; }
  static std::vector<double> q_block(const Pose3& p) {
    return {p.q.x(), p.q.y(), p.q.z(), p.q.w()};
  }
};

// --- RelativePose2Residual -----------------------------------------------------------------

TEST_F(ResidualTest, RelativePose2JacobianAtRandomPoints) {
  for (int i = 0; i < 20; ++i) {
    const RelativePose2Residual f(random_pose2(1), random_sqrt_information<3>());
    expect_jacobians_match<RelativePose2Residual, 3, 3, 3>(
        f, {block(random_pose2()), block(random_pose2())});
  }
}

TEST_F(ResidualTest, RelativePose2AcrossTheAngleWrap) {
  const Pose2 delta(0.4, -0.1, 0.1);
  const Eigen::Matrix3d s = random_sqrt_information<3>();
  const RelativePose2Residual f(delta, s);
  // a just below +π, b = a · delta just above -π after wrapping.
  const Pose2 a(1.0, 2.0, M_PI - 0.05);
  const Pose2 b = a.compose(delta);
  ASSERT_LT(b.theta, 0.0);
  double r[3];
  const std::vector<double> av = block(a), bv = block(b);
  f(av.data(), bv.data(), r);
  EXPECT_LT(Eigen::Map<Eigen::Vector3d>(r).norm(), 1e-12);
  // Jacobians on both sides of ±π.
  expect_jacobians_match<RelativePose2Residual, 3, 3, 3>(f, {av, bv});
  expect_jacobians_match<RelativePose2Residual, 3, 3, 3>(
      f, {{1.0, 2.0, -M_PI + 0.02}, {1.3, 1.8, M_PI - 0.03}});
  // Sweeping b's raw heading through π: the residual is continuous and 2π-periodic.
  std::vector<double> prev;
  for (double th = M_PI - 0.3; th <= M_PI + 0.3; th += 0.01) {
    std::vector<double> bb = bv, bw = bv;
    bb[2] = th;
    bw[2] = th - 2 * M_PI;
    double r1[3], r2[3];
    f(av.data(), bb.data(), r1);
    f(av.data(), bw.data(), r2);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(r1[k], r2[k], 1e-9);
    if (!prev.empty()) {
      for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(r1[k] - prev[k]), 0.02 * s.norm() + 1e-9);
    }
    prev.assign(r1, r1 + 3);
  }
}

// --- RelativePose3Residual -----------------------------------------------------------------

TEST_F(ResidualTest, RelativePose3JacobianAmbientAndTangent) {
  for (int i = 0; i < 10; ++i) {
    const Pose3 a = random_pose3(), b = random_pose3();
    const RelativePose3Residual f(random_pose3(1), random_sqrt_information<6>());
    const Blocks blocks{t_block(a), q_block(a), t_block(b), q_block(b)};
    expect_jacobians_match<RelativePose3Residual, 6, 3, 4, 3, 4>(f, blocks);
    ceres::AutoDiffCostFunction<RelativePose3Residual, 6, 3, 4, 3, 4> cost(
        new RelativePose3Residual(f));
    expect_tangent_jacobian_matches(cost, blocks, 1);
    expect_tangent_jacobian_matches(cost, blocks, 3);
  }
}

TEST_F(ResidualTest, RelativePose3IsZeroAtTheMeasurementForEitherQuaternionSign) {
  const Pose3 a = random_pose3(), delta = random_pose3(1);
  const Pose3 b = a.compose(delta);
  const RelativePose3Residual f(delta, random_sqrt_information<6>());
  Pose3 b_neg = b;
  b_neg.q.coeffs() = -b.q.coeffs();  // same rotation, other hemisphere
  for (const Pose3& bb : {b, b_neg}) {
    const std::vector<double> ta = t_block(a), qa = q_block(a), tb = t_block(bb), qb = q_block(bb);
    double r[6];
    f(ta.data(), qa.data(), tb.data(), qb.data(), r);
    EXPECT_LT(Eigen::Map<Vector6d>(r).norm(), 1e-9);
  }
}

// --- PoseFix2Residual / PoseFix3Residual ----------------------------------------------------

TEST_F(ResidualTest, PoseFix2JacobianFullAndRankDeficient) {
  const Eigen::Matrix3d position_only =
      sqrt_information<3>(Eigen::Vector3d(100, 100, 0).asDiagonal());
  Eigen::Matrix3d rank_one = Eigen::Matrix3d::Zero();
  rank_one.row(0) = Eigen::RowVector3d(1, -2, 0.5);
  for (int i = 0; i < 10; ++i) {
    for (const Eigen::Matrix3d& s : {random_sqrt_information<3>(), position_only, rank_one}) {
      const PoseFix2Residual f(random_pose2(), s);
      expect_jacobians_match<PoseFix2Residual, 3, 3>(f, {block(random_pose2())});
    }
  }
  // A position-only fix does not care about the heading.
  const PoseFix2Residual f(Pose2(1, 2, 0.3), position_only);
  double r1[3], r2[3];
  const double p1[3] = {1.5, 2.5, 0.3}, p2[3] = {1.5, 2.5, -2.0};
  f(p1, r1);
  f(p2, r2);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r1[k], r2[k], 1e-12);
}

TEST_F(ResidualTest, PoseFix2AcrossTheAngleWrap) {
  const PoseFix2Residual f(Pose2(0, 0, M_PI - 0.01), Eigen::Matrix3d::Identity());
  const std::vector<double> p{0, 0, -M_PI + 0.01};
  double r[3];
  f(p.data(), r);
  EXPECT_NEAR(r[2], 0.02, 1e-12);  // 0.02 rad apart, not 2π − 0.02
  expect_jacobians_match<PoseFix2Residual, 3, 3>(f, {p});
}

TEST_F(ResidualTest, PoseFix3JacobianFullAndPositionOnly) {
  Matrix6d position_only_info = Matrix6d::Zero();
  position_only_info.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * 25.0;
  const Matrix6d position_only = sqrt_information<6>(position_only_info);
  for (int i = 0; i < 10; ++i) {
    for (const Matrix6d& s : {random_sqrt_information<6>(), position_only}) {
      const Pose3 x = random_pose3();
      const PoseFix3Residual f(random_pose3(), s);
      const Blocks blocks{t_block(x), q_block(x)};
      expect_jacobians_match<PoseFix3Residual, 6, 3, 4>(f, blocks);
      ceres::AutoDiffCostFunction<PoseFix3Residual, 6, 3, 4> cost(new PoseFix3Residual(f));
      expect_tangent_jacobian_matches(cost, blocks, 1);
    }
  }
}

// --- RangeResidual ---------------------------------------------------------------------------

TEST_F(ResidualTest, Range2And3Jacobians) {
  for (int i = 0; i < 20; ++i) {
    const RangeResidual<2> f2(uniform(0.5, 10), uniform(0.05, 1));
    expect_jacobians_match<RangeResidual<2>, 1, 3, 2>(
        f2, {block(random_pose2()), {uniform(-5, 5), uniform(-5, 5)}});
    const RangeResidual<3> f3(uniform(0.5, 10), uniform(0.05, 1));
    expect_jacobians_match<RangeResidual<3>, 1, 3, 3>(
        f3, {{uniform(-5, 5), uniform(-5, 5), uniform(-5, 5)},
             {uniform(-5, 5), uniform(-5, 5), uniform(-5, 5)}});
  }
}

TEST_F(ResidualTest, RangeGradientIsFiniteAtTheLandmark) {
  const RangeResidual<2> f(2.0, 0.1);
  ceres::AutoDiffCostFunction<RangeResidual<2>, 1, 3, 2> cost(new RangeResidual<2>(f));
  const Evaluation e = evaluate(cost, {{1, 1, 0.3}, {1, 1}});
  for (const auto& j : e.jacobians)
    for (double v : j) EXPECT_TRUE(std::isfinite(v));
  EXPECT_NEAR(e.residuals[0], -20.0, 1e-4);
}

// --- RssiResidual ----------------------------------------------------------------------------

TEST_F(ResidualTest, Rssi2And3Jacobians) {
  for (int i = 0; i < 20; ++i) {
    const RssiResidual<2> f2(uniform(-90, -40), uniform(2, 8), 1.0, 0.5, uniform(0, 3));
    expect_jacobians_match<RssiResidual<2>, 1, 3, 2, 2>(f2, {block(random_pose2(10)),
                                                             {uniform(-10, 10), uniform(-10, 10)},
                                                             {uniform(-50, -30), uniform(1.5, 4)}});
    const RssiResidual<3> f3(uniform(-90, -40), uniform(2, 8), 0.1, 0.5);
    expect_jacobians_match<RssiResidual<3>, 1, 3, 3, 2>(
        f3, {{uniform(-10, 10), uniform(-10, 10), uniform(0, 3)},
             {uniform(-10, 10), uniform(-10, 10), uniform(0, 3)},
             {uniform(-50, -30), uniform(1.5, 4)}});
  }
}

TEST_F(ResidualTest, RssiAtTheAccessPointHasAFiniteGradient) {
  // Robot exactly at the AP: the distance floor keeps value and gradient finite.
  for (double height : {0.0, 2.0}) {
    const RssiResidual<2> f(-35, 4, 1.0, 0.5, height);
    ceres::AutoDiffCostFunction<RssiResidual<2>, 1, 3, 2, 2> cost(new RssiResidual<2>(f));
    const Blocks blocks{{3, 4, 1.0}, {3, 4}, {-40, 2}};
    const Evaluation e = evaluate(cost, blocks);
    ASSERT_TRUE(std::isfinite(e.residuals[0]));
    for (const auto& j : e.jacobians)
      for (double v : j) EXPECT_TRUE(std::isfinite(v));
    // Stationary in position there (symmetry), sensitive to the path loss.
    EXPECT_NEAR(e.jacobians[0][0], 0.0, 1e-12);
    EXPECT_NEAR(e.jacobians[1][1], 0.0, 1e-12);
    EXPECT_NEAR(e.jacobians[2][0], -0.25, 1e-12);  // −1/σ
    expect_jacobians_match<RssiResidual<2>, 1, 3, 2, 2>(f, blocks);
  }
  const RssiResidual<3> f3(-35, 4, 1.0, 0.5);
  expect_jacobians_match<RssiResidual<3>, 1, 3, 3, 2>(f3, {{1, 2, 3}, {1, 2, 3}, {-40, 2}});
}

TEST_F(ResidualTest, RssiMatchesThePathLossModel) {
  // Predicted power at 10 m with P(d0) = −40, η = 2, d0 = 1: −60 dBm; no floor, no height.
  const RssiResidual<2> f(-60, 5, 1.0, 0.0, 0.0);
  const double robot[3] = {0, 0, 0}, ap[2] = {6, 8}, pl[2] = {-40, 2};
  double r;
  f(robot, ap, pl, &r);
  EXPECT_NEAR(r, 0.0, 1e-12);
  EXPECT_NEAR(range_from_rssi(-60, PathLoss{-40, 2, 1}), 10.0, 1e-12);
}

// --- priors ----------------------------------------------------------------------------------

TEST_F(ResidualTest, PriorJacobians) {
  for (int i = 0; i < 5; ++i) {
    const PathLossPriorResidual pl(uniform(-50, -30), uniform(1, 5), uniform(1.5, 3),
                                   uniform(0.1, 1));
    expect_jacobians_match<PathLossPriorResidual, 2, 2>(pl, {{uniform(-50, -30), uniform(1, 4)}});
    const double m2[2] = {uniform(-5, 5), uniform(-5, 5)};
    expect_jacobians_match<PointPriorResidual<2>, 2, 2>(PointPriorResidual<2>(m2, 0.7),
                                                        {{uniform(-5, 5), uniform(-5, 5)}});
    const double m3[3] = {uniform(-5, 5), uniform(-5, 5), uniform(-5, 5)};
    expect_jacobians_match<PointPriorResidual<3>, 3, 3>(
        PointPriorResidual<3>(m3, 2.0), {{uniform(-5, 5), uniform(-5, 5), uniform(-5, 5)}});
  }
}

// --- whitening -------------------------------------------------------------------------------

TEST_F(ResidualTest, SqrtInformationSquaresBackEvenWhenRankDeficient) {
  Matrix6d a = Matrix6d::Zero();
  a.topLeftCorner<2, 6>() << 1, 2, 0, 0, 1, 0, 0, 1, 3, 0, 0, 1;
  const Matrix6d info = a.transpose() * a;  // rank 2
  const Matrix6d s = sqrt_information<6>(info);
  EXPECT_LT((s.transpose() * s - info).norm(), 1e-9);
  const Eigen::Matrix3d cov = Eigen::Vector3d(0.04, 0.09, 0.01).asDiagonal();
  const Eigen::Matrix3d sc = sqrt_information_from_covariance<3>(cov);
  EXPECT_LT((sc.transpose() * sc * cov - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  Matrix6d m = Matrix6d::Zero();
  m(0, 0) = 1;
  m(1, 5) = m(5, 1) = 2;
  m(5, 5) = 3;
  const Eigen::Matrix3d p = planar_block(m);
  EXPECT_EQ(p(0, 0), 1);
  EXPECT_EQ(p(1, 2), 2);
  EXPECT_EQ(p(2, 2), 3);
}

}  // namespace
}  // namespace wisp
