#pragma once
// ORB features spread evenly over the image: FAST corners found cell by cell on every pyramid
// level (with a lower threshold in cells where the first finds none), then taken round-robin
// from the cells, strongest first, until the level's share of the budget is reached. This is
// what keeps tracking alive on weakly textured parts of a scene, where OpenCV's global top-N
// would put every feature on the one strongly textured object.
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

namespace wisp::vision {

struct OrbOptions {
  int features = 1000;       ///< total budget over all levels
  int levels = 8;            ///< pyramid levels
  double scale = 1.2;        ///< scale between levels
  int fast_threshold = 20;   ///< FAST threshold tried first in each cell
  int fast_min_threshold = 7;///< retried in cells where the first finds nothing
  int cell_px = 30;          ///< cell side, pixels of the level image
};

class OrbExtractor {
 public:
  explicit OrbExtractor(const OrbOptions& o);
  /// Keypoints in level-0 pixels (octave = level, angle in degrees) and their 32-byte
  /// descriptors, one row each, of an 8-bit grey image.
  void extract(const cv::Mat& gray, std::vector<cv::KeyPoint>& keypoints,
               cv::Mat& descriptors) const;
  const std::vector<double>& scales() const { return scales_; }

 private:
  OrbOptions o_;
  std::vector<double> scales_;
  std::vector<int> per_level_;
  std::vector<int> umax_;  ///< half-widths of the circular orientation patch, by row
  cv::Ptr<cv::ORB> orb_;
};

}  // namespace wisp::vision
