#include "depth_fallback.hpp"

#include <algorithm>
#include <string>

#include "motion_error.hpp"

namespace wisp::vision {

void DepthFallback::calibrate(const cv::Mat& depth_m, const CameraIntrinsics& k,
                              const Eigen::Isometry3d& orb_motion, const Matrix6d& orb_covariance) {
  // From rest, so ICP's error is its own; the prior only keeps the solve regular: 1 km, 1000 rad.
  const DepthIcpResult r = align_depth(previous_, depth_m, k, Eigen::Isometry3d::Identity(),
                                       Matrix6d::Identity() * 1e-6, o_.icp);
  if (!r.ok) return;
  calibration_.add(r, orb_motion, orb_covariance);
  ++calibration_frames_;
}

void DepthFallback::start_stretch() {
  if (calibrating()) stretch_inflation_ = calibration_.inflation();
}

std::optional<DepthIcpResult> DepthFallback::motion(const cv::Mat& depth_m,
                                                    const CameraIntrinsics& k,
                                                    const Eigen::Isometry3d& guess,
                                                    const Matrix6d& prior) {
  DepthIcpResult r = align_depth(previous_, depth_m, k, guess, prior, o_.icp,
                                 calibrated() ? &stretch_inflation_ : nullptr);
  if (!r.ok) {
    ++failed_;
    return std::nullopt;
  }
  ++frames_;
  min_eigenvalues_.push_back((calibrated() ? 1 : o_.information_scale) * r.min_eigenvalue);
  return r;
}

Matrix6d DepthFallback::information(const DepthIcpResult& r) const {
  return calibrated() ? r.information : Matrix6d(o_.information_scale * r.information);
}

void DepthFallback::put_metrics(Metrics& m) const {
  m["icp.frames"] = frames_;
  m["icp.failed"] = failed_;
  std::vector<double> eig = min_eigenvalues_;
  m["icp.min_eigenvalue_median"] = eig.empty() ? 0 : median_in_place(eig);
  if (!calibrating()) return;
  // The inflation of ICP's information per camera axis and decade of strength.
  const IcpInflation k = calibration_.inflation();
  m["icp.calibration_frames"] = calibration_frames_;
  const char* axes[IcpInflation::kAxes] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  for (int a = 0; a < IcpInflation::kAxes; ++a)
    for (int d = 0; d < IcpInflation::kDecades; ++d) {
      const double inflation = k.k[static_cast<size_t>(IcpInflation::bin(a, d))];
      if (inflation > 0)
        m["icp.inflation_" + std::string(axes[a]) + "_1e-" + std::to_string(d)] = inflation;
    }
}

}  // namespace wisp::vision
