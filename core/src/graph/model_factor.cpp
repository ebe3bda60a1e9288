#include "graph/model_factor.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace wisp {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class ModelCost final : public ceres::CostFunction {
 public:
  ModelCost(bool se3, std::shared_ptr<const PoseResidualModel> model)
      : se3_(se3), model_(std::move(model)) {
    set_num_residuals(model_->residual_size());
    for (int i = 0; i < model_->pose_count(); ++i) {
      if (se3_) {
        mutable_parameter_block_sizes()->push_back(3);
        mutable_parameter_block_sizes()->push_back(4);
      } else {
        mutable_parameter_block_sizes()->push_back(3);
      }
    }
  }

  bool Evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = model_->pose_count(), m = model_->residual_size();
    std::vector<double> poses(7 * n), jac(static_cast<size_t>(7 * m * n)), conversion(21 * n);
    std::vector<const double*> pose_ptrs(n);
    std::vector<double*> jac_ptrs(n, nullptr);
    for (int i = 0; i < n; ++i) {
      double* p = &poses[7 * i];
      if (se3_) {
        for (int k = 0; k < 3; ++k) p[k] = parameters[2 * i][k];
        for (int k = 0; k < 4; ++k) p[3 + k] = parameters[2 * i + 1][k];
      } else {
        planar_pose_numbers(parameters[i], p, &conversion[21 * i]);
      }
      pose_ptrs[i] = p;
      if (jacobians) jac_ptrs[i] = &jac[static_cast<size_t>(7 * m * i)];
    }
    if (!model_->evaluate(pose_ptrs.data(), residuals, jacobians ? jac_ptrs.data() : nullptr))
      return false;
    if (!jacobians) return true;
    for (int i = 0; i < n; ++i) {
      const Eigen::Map<const RowMajor> J(jac_ptrs[i], m, 7);
      if (se3_) {
        if (jacobians[2 * i]) Eigen::Map<RowMajor>(jacobians[2 * i], m, 3) = J.leftCols(3);
        if (jacobians[2 * i + 1]) Eigen::Map<RowMajor>(jacobians[2 * i + 1], m, 4) = J.rightCols(4);
      } else if (jacobians[i]) {
        const Eigen::Map<const RowMajor> C(&conversion[21 * i], 7, 3);
        Eigen::Map<RowMajor>(jacobians[i], m, 3) = J * C;
      }
    }
    return true;
  }

 private:
  bool se3_;
  std::shared_ptr<const PoseResidualModel> model_;
};

}  // namespace

ceres::CostFunction* make_model_cost(bool se3, std::shared_ptr<const PoseResidualModel> model) {
  if (!model || model->residual_size() < 1 || model->pose_count() < 1 || model->pose_count() > 2)
    return nullptr;
  return new ModelCost(se3, std::move(model));
}

}  // namespace wisp
