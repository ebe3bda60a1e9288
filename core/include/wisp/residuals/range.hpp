#pragma once
// Range factor between the robot and a point landmark (beacon, anchor, AP).
#include <cmath>

namespace wisp {

/// (|landmark − robot| − range) / sigma over the robot block (first Dim values are the
/// position, as in RssiResidual) and the landmark position block (Dim values).
template <int Dim>
class RangeResidual {
  static_assert(Dim == 2 || Dim == 3, "RangeResidual works in 2-D or 3-D");

 public:
  static constexpr int kResiduals = 1;
  RangeResidual(double range_m, double sigma_m) : range_m_(range_m), sigma_m_(sigma_m) {}

  template <typename T>
  bool operator()(const T* robot, const T* landmark, T* residual) const {
    using std::sqrt;
    T d2 = T(1e-12);  // keeps the gradient finite when robot and landmark coincide
    for (int i = 0; i < Dim; ++i) d2 += (landmark[i] - robot[i]) * (landmark[i] - robot[i]);
    residual[0] = (sqrt(d2) - T(range_m_)) / T(sigma_m_);
    return true;
  }

 private:
  double range_m_, sigma_m_;
};

}  // namespace wisp
