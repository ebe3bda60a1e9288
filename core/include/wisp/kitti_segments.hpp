#pragma once
// KITTI odometry benchmark errors (the devkit's evaluate_odometry): relative translation and
// rotation error over path segments of 100, 200, ..., 800 m of the reference.
#include <vector>

#include "wisp/estimate.hpp"

namespace wisp {

struct KittiSegmentLength {
  double length_m = 0;
  size_t segments = 0;              ///< segments of this length found
  double translation_percent = 0;   ///< mean ‖t(E)‖ / length, in %
  double rotation_deg_per_100m = 0; ///< mean angle(E) / length, in degrees per 100 m
};

struct KittiSegmentResult {
  size_t segments = 0;  ///< all lengths together
  double translation_percent = 0;
  double rotation_deg_per_100m = 0;
  std::vector<KittiSegmentLength> lengths;  ///< the lengths with at least one segment
};

/// The devkit's rule on matched poses (reference[i] with estimate[i]): a segment starts at
/// every 10th pose and ends at the first pose whose distance along the reference exceeds the
/// start's by the length; E = (P_a⁻¹ P_b)⁻¹ (Q_a⁻¹ Q_b); the angle is acos((tr R(E) − 1)/2).
/// Averages are over segments, as the devkit's. Distances are summed in single precision as
/// the devkit's are (so segments end on the same poses); errors are computed in double. Throws DataError when no segment fits (a
/// reference shorter than 100 m) or the lengths differ.
KittiSegmentResult kitti_segment_errors(const Trajectory& reference, const Trajectory& estimate);

}  // namespace wisp
