// The KITTI devkit's segment errors (devkit_odometry, evaluate_odometry.cpp: trajectoryDistances,
// lastFrameFromSegmentLength, calcSequenceErrors, rotationError), written for wisp's poses.
#include "wisp/kitti_segments.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "wisp/error.hpp"

namespace wisp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr size_t kStepFrames = 10;  // the devkit's step_size: a segment starts every 10 frames
constexpr double kLengths[] = {100, 200, 300, 400, 500, 600, 700, 800};

// The devkit sums distances in single precision; so do we, so that segments end where its end.
std::vector<float> distances_along(const Trajectory& t) {
  std::vector<float> d(t.size(), 0.0f);
  for (size_t i = 1; i < t.size(); ++i) {
    const Eigen::Vector3f step = (t[i - 1].pose.t - t[i].pose.t).cast<float>();
    d[i] = d[i - 1] + std::sqrt(step.x() * step.x() + step.y() * step.y() + step.z() * step.z());
  }
  return d;
}

// The first pose farther along than start by `length`; -1 when the path ends before.
long last_frame(const std::vector<float>& d, size_t first, float length) {
  for (size_t i = first; i < d.size(); ++i)
    if (d[i] > d[first] + length) return static_cast<long>(i);
  return -1;
}

// The devkit's rotationError: acos of the clamped cosine, as it computes it.
double rotation_error(const Pose3& e) {
  const Eigen::Matrix3d R = e.q.toRotationMatrix();
  const double c = 0.5 * (R(0, 0) + R(1, 1) + R(2, 2) - 1.0);
  return std::acos(std::max(std::min(c, 1.0), -1.0));
}

}  // namespace

KittiSegmentResult kitti_segment_errors(const Trajectory& reference, const Trajectory& estimate) {
  if (reference.size() != estimate.size())
    throw DataError("KITTI segments need matched poses, found " +
                    std::to_string(reference.size()) + " reference and " +
                    std::to_string(estimate.size()) + " estimate poses");
  const std::vector<float> d = distances_along(reference);
  KittiSegmentResult r;
  double t_sum = 0, r_sum = 0;
  for (double length : kLengths) {
    KittiSegmentLength row;
    row.length_m = length;
    double t_len = 0, r_len = 0;
    for (size_t first = 0; first < reference.size(); first += kStepFrames) {
      const long last = last_frame(d, first, static_cast<float>(length));
      if (last < 0) continue;
      const Pose3 gt = reference[first].pose.between(reference[static_cast<size_t>(last)].pose);
      const Pose3 est = estimate[first].pose.between(estimate[static_cast<size_t>(last)].pose);
      const Pose3 error = est.between(gt);
      t_len += error.t.norm() / length;
      r_len += rotation_error(error) / length;
      ++row.segments;
    }
    if (row.segments == 0) continue;
    t_sum += t_len;
    r_sum += r_len;
    r.segments += row.segments;
    row.translation_percent = 100.0 * t_len / static_cast<double>(row.segments);
    row.rotation_deg_per_100m = 100.0 * (180.0 / kPi) * r_len / static_cast<double>(row.segments);
    r.lengths.push_back(row);
  }
  if (r.segments == 0)
    throw DataError("expected a reference path of at least 100 m for KITTI segments, found " +
                    std::to_string(d.empty() ? 0.0f : d.back()) + " m");
  r.translation_percent = 100.0 * t_sum / static_cast<double>(r.segments);
  r.rotation_deg_per_100m = 100.0 * (180.0 / kPi) * r_sum / static_cast<double>(r.segments);
  return r;
}

}  // namespace wisp
