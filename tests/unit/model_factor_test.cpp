// A plugin's PoseResidualModel as the graph's Ceres cost (graph/model_factor.hpp): hand-computed
// residuals, and Jacobians on the se2 and se3 node blocks against central differences.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "graph/model_factor.hpp"
#include "wisp/pose_residual.hpp"

namespace wisp {
namespace {

// Two residuals on one pose: the y coordinate and the heading's sine, each against a target.
struct YAndHeading {
  double y, sin_heading;
  template <class T>
  bool operator()(const T* p, T* r) const {
    // sin(θ) from the quaternion of a rotation about z: 2 qz qw.
    r[0] = (p[1] - T(y)) / T(0.1);
    r[1] = (T(2) * p[5] * p[6] - T(sin_heading)) / T(0.05);
    return true;
  }
};

std::shared_ptr<const PoseResidualModel> model() {
  return std::make_shared<AutoDiffPoseResidual<YAndHeading, 2>>("y_heading", YAndHeading{1.0, 0.5});
}

// ∂r/∂block by central differences of the cost itself.
std::vector<double> numeric_jacobian(ceres::CostFunction& cost, std::vector<std::vector<double>> blocks,
                                     size_t which) {
  const int m = cost.num_residuals();
  const int k = static_cast<int>(blocks[which].size());
  std::vector<double> J(m * k);
  for (int c = 0; c < k; ++c) {
    const double h = 1e-6;
    std::vector<double> plus(m), minus(m);
    auto eval = [&](double delta, std::vector<double>& out) {
      auto b = blocks;
      b[which][c] += delta;
      std::vector<const double*> p;
      for (auto& x : b) p.push_back(x.data());
      cost.Evaluate(p.data(), out.data(), nullptr);
    };
    eval(h, plus);
    eval(-h, minus);
    for (int r = 0; r < m; ++r) J[r * k + c] = (plus[r] - minus[r]) / (2 * h);
  }
  return J;
}

TEST(ModelFactor, Se2NodeGivesTheHandComputedResidualAndNumericJacobian) {
  std::unique_ptr<ceres::CostFunction> cost(make_model_cost(false, model()));
  ASSERT_TRUE(cost);
  ASSERT_EQ(cost->parameter_block_sizes(), std::vector<int32_t>({3}));
  std::vector<std::vector<double>> blocks{{2.0, 1.3, 0.4}};
  const double* p[] = {blocks[0].data()};
  double r[2], J[6];
  double* jac[] = {J};
  ASSERT_TRUE(cost->Evaluate(p, r, jac));
  EXPECT_NEAR(r[0], (1.3 - 1.0) / 0.1, 1e-12);
  EXPECT_NEAR(r[1], (std::sin(0.4) - 0.5) / 0.05, 1e-12);
  const std::vector<double> numeric = numeric_jacobian(*cost, blocks, 0);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(J[i], numeric[i], 1e-6) << i;
  EXPECT_NEAR(J[1 * 3 + 2], std::cos(0.4) / 0.05, 1e-9);  // ∂r1/∂θ by hand
}

TEST(ModelFactor, Se3NodeHandsTranslationAndQuaternionBlocksThrough) {
  std::unique_ptr<ceres::CostFunction> cost(make_model_cost(true, model()));
  ASSERT_TRUE(cost);
  ASSERT_EQ(cost->parameter_block_sizes(), std::vector<int32_t>({3, 4}));
  const double half = 0.2;
  std::vector<std::vector<double>> blocks{{2.0, 1.3, 0.7}, {0, 0, std::sin(half), std::cos(half)}};
  const double* p[] = {blocks[0].data(), blocks[1].data()};
  double r[2], Jt[6], Jq[8];
  double* jac[] = {Jt, Jq};
  ASSERT_TRUE(cost->Evaluate(p, r, jac));
  EXPECT_NEAR(r[1], (std::sin(2 * half) - 0.5) / 0.05, 1e-12);
  const auto nt = numeric_jacobian(*cost, blocks, 0), nq = numeric_jacobian(*cost, blocks, 1);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(Jt[i], nt[i], 1e-6) << i;
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(Jq[i], nq[i], 1e-6) << i;
}

TEST(ModelFactor, AMissingOrEmptyModelMakesNoCost) {
  EXPECT_EQ(make_model_cost(false, nullptr), nullptr);
}

TEST(PlanarPoseNumbers, JacobianMatchesCentralDifferences) {
  const double xyt[3] = {1.0, -2.0, 2.5};
  double pose[7], J[21];
  planar_pose_numbers(xyt, pose, J);
  EXPECT_NEAR(pose[5] * pose[5] + pose[6] * pose[6], 1.0, 1e-15);
  for (int c = 0; c < 3; ++c) {
    double a[3] = {xyt[0], xyt[1], xyt[2]}, b[3] = {xyt[0], xyt[1], xyt[2]}, pa[7], pb[7];
    a[c] += 1e-6;
    b[c] -= 1e-6;
    planar_pose_numbers(a, pa, nullptr);
    planar_pose_numbers(b, pb, nullptr);
    for (int r = 0; r < 7; ++r) EXPECT_NEAR(J[r * 3 + c], (pa[r] - pb[r]) / 2e-6, 1e-8) << r << c;
  }
}

}  // namespace
}  // namespace wisp
