#pragma once
// One camera frame as the tracker sees it: ORB keypoints with descriptors, the depth at each
// keypoint, a grid for looking up keypoints near a pixel, and what each keypoint is matched to.
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "orb_extractor.hpp"
#include "wisp/sample.hpp"

namespace wisp::vision {

/// Depth sampling of a frame.
struct DepthOptions {
  double min_m = 0.1;   ///< nearer depths are invalid
  double max_m = 4.0;   ///< farther depths (and 65535, the 7-Scenes/Kinect no-depth) are invalid
  /// Optional registration of depth to colour: depth camera intrinsics and the depth-to-colour
  /// transform; when `enabled` each keypoint's depth is read at the depth pixel that maps to it.
  bool register_depth = false;
  /// Keypoints whose depth differs from a valid depth within edge_radius_px by more than
  /// edge_ratio × depth get no depth (0 radius: off).
  int edge_radius_px = 0;
  double edge_ratio = 0.05;
  CameraIntrinsics depth_intrinsics;
  Eigen::Isometry3d colour_from_depth = Eigen::Isometry3d::Identity();
};

struct Frame {
  double t = 0;
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;            ///< N x 32 bytes
  std::vector<float> depth;       ///< metres at each keypoint, 0 when invalid
  std::vector<int> point;         ///< map point id per keypoint, -1 when none
  std::vector<Eigen::Vector3d> xw;///< world position a keypoint is matched to (map or temporary)
  std::vector<char> matched;      ///< keypoint has a 3-D correspondence in xw
  std::vector<char> outlier;      ///< rejected by the last pose optimisation
  Eigen::Isometry3d T_wc = Eigen::Isometry3d::Identity();  ///< camera to world

  /// Builds the frame: extracts features of `gray` and samples `depth_m` (CV_32F metres).
  void build(double time, const cv::Mat& gray, const cv::Mat& depth_m, const OrbExtractor& orb,
             const DepthOptions& d);
  size_t size() const { return keypoints.size(); }
  /// Keypoints within r pixels of (u, v) on levels [min_level, max_level].
  std::vector<int> near(double u, double v, double r, int min_level, int max_level) const;
  /// Camera-frame 3-D point of keypoint i from its depth (requires depth[i] > 0).
  Eigen::Vector3d unproject(int i) const;
  void clear_matches();

  CameraIntrinsics k;
  int width = 0, height = 0;

 private:
  static constexpr int kCell = 16;
  int cols_ = 0, rows_ = 0;
  std::vector<std::vector<int>> grid_;
};

/// `T` with its rotation projected back onto SO(3) (through a normalised quaternion).
/// Every pose the tracker composes goes through this: Isometry3d::inverse() transposes the
/// linear part, so a rotation that is off SO(3) by ε makes last⁻¹·current, and the prediction
/// last·velocity built from it, off by about 2.4 ε. Unchecked, rounding error (1e-16) grew
/// frame after frame to a 23 % skew of the temporary points within a second on the
/// simulator (then degree jumps of heading when the tracker fell back to a keyframe).
inline Eigen::Isometry3d orthonormalised(const Eigen::Isometry3d& T) {
  Eigen::Isometry3d out = T;
  out.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return out;
}

/// Hamming distance of two 32-byte ORB descriptors.
int hamming(const uchar* a, const uchar* b);

/// Depth in metres (CV_32F, 0 = invalid) of a 16-bit depth image in `unit_m` metres per unit,
/// registered to the colour camera `colour` when d.register_depth.
cv::Mat depth_to_metres(const cv::Mat& depth16, double unit_m, const DepthOptions& d,
                        const CameraIntrinsics& colour);

}  // namespace wisp::vision
