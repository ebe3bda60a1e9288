#include "odometry_emulation.hpp"

#include <algorithm>
#include <cmath>

namespace wisp::ilc {

bool waypoint_pose(const std::vector<Waypoint>& w, double t_ms, Pose2& pose) {
  if (w.empty() || t_ms < double(w.front().t_ms) || t_ms > double(w.back().t_ms)) return false;
  // Segment [k, k+1] holding t_ms (the last one at the very end).
  size_t k = 0;
  while (k + 2 < w.size() && double(w[k + 1].t_ms) < t_ms) ++k;
  if (w.size() == 1) {
    pose = Pose2(w[0].x, w[0].y, 0.0);
    return true;
  }
  const Waypoint& a = w[k];
  const Waypoint& b = w[k + 1];
  const double span = double(b.t_ms - a.t_ms);
  const double u = span > 0 ? std::clamp((t_ms - double(a.t_ms)) / span, 0.0, 1.0) : 1.0;
  // Heading: this segment's direction, or the nearest earlier (else later) one that moves.
  double heading = 0;
  bool found = false;
  for (size_t j = k + 1; j-- > 0 && !found;) {
    const double dx = w[j + 1].x - w[j].x, dy = w[j + 1].y - w[j].y;
    if (std::hypot(dx, dy) > 1e-6) heading = std::atan2(dy, dx), found = true;
  }
  for (size_t j = k + 1; j + 1 < w.size() && !found; ++j) {
    const double dx = w[j + 1].x - w[j].x, dy = w[j + 1].y - w[j].y;
    if (std::hypot(dx, dy) > 1e-6) heading = std::atan2(dy, dx), found = true;
  }
  pose = Pose2(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), heading);
  return true;
}

const Pose2& OdometryEmulator::step(const Pose2& truth) {
  if (!started_) {
    started_ = true;
    last_truth_ = odom_ = truth;
    return odom_;
  }
  const Pose2 inc = last_truth_.between(truth);
  last_truth_ = truth;
  const double ds = std::hypot(inc.x, inc.y);
  distance_m_ += ds;
  // Random walks: the variance of the distance grows with the distance, the heading's with
  // the angle turned and the distance walked.
  const double sigma_s = noise_.trans * std::sqrt(ds);
  const double sigma_th = std::sqrt(noise_.rot * noise_.rot * std::abs(inc.theta) +
                                    noise_.rot_per_m * noise_.rot_per_m * ds);
  const double n_s = gauss_(rng_), n_th = gauss_(rng_);
  const double scale = ds > 0 ? 1.0 + sigma_s * n_s / ds : 1.0;
  odom_ = odom_.compose(Pose2(inc.x * scale, inc.y * scale, inc.theta + sigma_th * n_th));
  return odom_;
}

}  // namespace wisp::ilc
