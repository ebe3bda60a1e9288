#pragma once
// The depth fallback: a frame ORB loses is carried by point-to-plane ICP between the last
// depth image and this one, pulled toward the constant-velocity guess. The walls' shape gives
// the turns and the sideways motion; an axis the geometry leaves free stays the guess's.
// ICP's information is either scaled by a hand-set factor or, with `calibrate`, measured
// against ORB on the frames ORB tracks (depth_icp.hpp's IcpCalibration); a lost stretch uses
// the calibration as it stood when the stretch began.
#include <cstddef>
#include <optional>
#include <vector>
#include <opencv2/core.hpp>

#include "depth_icp.hpp"
#include "wisp/plugin.hpp"

namespace wisp::vision {

struct DepthFallbackOptions {
  /// Carry lost frames by ICP; off, a lost frame's motion is the guess alone.
  bool enabled = false;
  /// The ICP solve's own options.
  DepthIcpOptions icp;
  /// Factor on ICP's information JᵀJ when it is not calibrated.
  double information_scale = 0.01;
  /// Measure ICP's information against ORB's motion on tracked frames.
  bool calibrate = false;
};

/// Not thread-safe: one per sensor, used from its `process` (one thread).
class DepthFallback {
 public:
  /// `calibration_samples`: samples an axis and decade needs before its inflation is used.
  DepthFallback(const DepthFallbackOptions& o, size_t calibration_samples)
      : o_(o), calibration_(calibration_samples) {}

  bool enabled() const { return o_.enabled; }
  bool calibrating() const { return o_.enabled && o_.calibrate; }
  /// A previous depth image is there to align to.
  bool has_previous() const { return !previous_.empty(); }
  /// The depth image the next frame is aligned to (kept only when the fallback is on).
  void remember(const cv::Mat& depth_m) {
    if (o_.enabled) previous_ = depth_m;
  }

  /// Two tracked frames: ICP from rest against ORB's motion and its covariance, into the
  /// calibration.
  void calibrate(const cv::Mat& depth_m, const CameraIntrinsics& k,
                 const Eigen::Isometry3d& orb_motion, const Matrix6d& orb_covariance);
  /// A lost stretch begins: its frames use the calibration as it is now.
  void start_stretch();
  /// The camera motion from the previous depth image to `depth_m`, pulled toward `guess` with
  /// the information `prior`; nullopt when ICP fails (counted).
  std::optional<DepthIcpResult> motion(const cv::Mat& depth_m, const CameraIntrinsics& k,
                                       const Eigen::Isometry3d& guess, const Matrix6d& prior);
  /// The information of a motion `motion` returned: calibrated, or scaled by information_scale.
  Matrix6d information(const DepthIcpResult& r) const;

  /// icp.frames, icp.failed, icp.min_eigenvalue_median, and with calibration its inflations.
  void put_metrics(Metrics& m) const;

 private:
  bool calibrated() const { return calibrating() && stretch_inflation_.ready(); }

  DepthFallbackOptions o_;
  cv::Mat previous_;                 ///< the last decoded depth (metres)
  IcpCalibration calibration_;       ///< ICP against ORB on the tracked frames
  IcpInflation stretch_inflation_;   ///< the calibration at this lost stretch's start
  double calibration_frames_ = 0;
  int frames_ = 0, failed_ = 0;
  std::vector<double> min_eigenvalues_;  ///< of each ICP motion's information
};

}  // namespace wisp::vision
