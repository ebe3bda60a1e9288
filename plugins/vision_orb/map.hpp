#pragma once
// The local map: 3-D points with their descriptors and observations, keyframes with everything
// needed to match against them later (keypoints, descriptors, depths: kept for loop closure),
// and the covisibility graph (keyframes weighted by how many points they share).
#include <deque>
#include <map>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "frame.hpp"

namespace wisp::vision {

struct MapPoint {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  cv::Mat descriptor;           ///< 1 x 32, the most representative of its observations
  std::map<int, int> obs;       ///< keyframe id -> keypoint index
  int first_kf = -1;            ///< keyframe that created it
  int ref_kf = -1;              ///< keyframe whose view sets the scale range
  float max_dist = 0, min_dist = 0;  ///< distances at which ORB can still see it
  int visible = 1, found = 1;   ///< frames it was predicted in view / actually matched
  bool bad = false;
  int last_local = -1;          ///< frame stamp: already in this frame's local map
  int last_matched = -1;        ///< frame stamp: already matched in this frame
};

struct KeyFrame {
  int id = -1;
  Frame frame;                  ///< pose in frame.T_wc; keypoints, descriptors, depth
  std::vector<int> points;      ///< map point per keypoint, -1 when none
  std::map<int, int> covis;     ///< keyframe id -> shared points
  int segment = 0;              ///< map segment: a new one starts when tracking re-initialises
  bool bad = false;
};

class Map {
 public:
  std::deque<MapPoint> points;
  std::deque<KeyFrame> keyframes;

  /// Adds the keyframe of `f`, observing its matched map points; returns its id.
  int add_keyframe(const Frame& f);
  /// A new point at `pos` seen by keypoint `kp` of keyframe `kf`.
  int add_point(const Eigen::Vector3d& pos, int kf, int kp);
  void add_observation(int point, int kf, int kp);
  void erase_observation(int point, int kf);
  /// Recomputes the covisibility edges of keyframe `kf` (and their reverse edges).
  void update_covisibility(int kf);
  /// Descriptor (medoid of its observations) and scale range of a point.
  void update_point(int point, const std::vector<double>& scales);
  /// Keyframes connected to `kf`, strongest first, at most n.
  std::vector<int> best_covisible(int kf, size_t n) const;
};

}  // namespace wisp::vision
