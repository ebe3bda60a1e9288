#pragma once
// Descriptor matching of a frame against 3-D points: by projection (search a window around
// where the point should appear, on the pyramid levels its distance predicts) and by brute
// force with a ratio test (PnP fallback, relocalisation).
#include <vector>

#include "frame.hpp"
#include "map.hpp"

namespace wisp::vision {

struct MatcherOptions {
  int max_distance = 100;      ///< Hamming distance accepted for a match (of 256 bits)
  double ratio = 0.9;          ///< best / second best within a window (same level) must be below
  double window_px = 15;       ///< search radius at level 0 (scaled by the level's scale)
  /// Keep only matches whose keypoint rotation (vs the candidate's) falls in the three most
  /// common 12-degree bins: wrong matches rotate at random, right ones together.
  bool check_orientation = false;  // measured: 0.205 m vs 0.137 m ATE on 7-Scenes 0-599 with it on
};

/// A point to look for in a frame.
struct Candidate {
  Eigen::Vector3d xw;
  const uchar* descriptor;
  int point = -1;   ///< map point id, -1 for a temporary point (from the last frame's depth)
  int level = -1;   ///< pyramid level it should appear on; -1: predict from min/max distance
  float min_dist = 0, max_dist = 0;
  float angle = -1; ///< keypoint angle (degrees) of the candidate's view, -1 when unknown
};

/// Matches candidates to unmatched keypoints of `f` at pose f.T_wc; `radius_scale` multiplies
/// the window. Sets f.matched/xw/point; returns the number of new matches.
int search_by_projection(Frame& f, const std::vector<Candidate>& c, const std::vector<double>& scales,
                         const MatcherOptions& o, double radius_scale);

/// Brute-force matches of f's keypoints to keyframe kf's map points (ratio test); pairs
/// (keypoint of f, map point id).
std::vector<std::pair<int, int>> match_keyframe(const Frame& f, const KeyFrame& kf, const Map& map,
                                                const MatcherOptions& o, double ratio);

}  // namespace wisp::vision
