#pragma once
// Priors on landmark parameters.
namespace wisp {

/// Pulls an AP's path loss [P(d0), η] toward prior values: e.g. per-AP η toward a global η.
class PathLossPriorResidual {
 public:
  static constexpr int kResiduals = 2;
  PathLossPriorResidual(double p0_dbm, double p0_sigma_db, double eta, double eta_sigma)
      : p0_(p0_dbm), p0_sigma_(p0_sigma_db), eta_(eta), eta_sigma_(eta_sigma) {}

  template <typename T>
  bool operator()(const T* path_loss, T* residual) const {
    residual[0] = (path_loss[0] - T(p0_)) / T(p0_sigma_);
    residual[1] = (path_loss[1] - T(eta_)) / T(eta_sigma_);
    return true;
  }

 private:
  double p0_, p0_sigma_, eta_, eta_sigma_;
};

/// Pulls a Dim-dimensional point toward `mean` with an isotropic sigma (a rough AP prior).
template <int Dim>
class PointPriorResidual {
 public:
  static constexpr int kResiduals = Dim;
  PointPriorResidual(const double* mean, double sigma_m) : sigma_m_(sigma_m) {
    for (int i = 0; i < Dim; ++i) mean_[i] = mean[i];
  }

  template <typename T>
  bool operator()(const T* point, T* residual) const {
    for (int i = 0; i < Dim; ++i) residual[i] = (point[i] - T(mean_[i])) / T(sigma_m_);
    return true;
  }

 private:
  double mean_[Dim];
  double sigma_m_;
};

}  // namespace wisp
