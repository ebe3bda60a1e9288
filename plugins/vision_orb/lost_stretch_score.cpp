#include "lost_stretch_score.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace wisp::vision {

void LostStretchScore::add(double t_from, double t_to, const Pose2& d, const Eigen::Matrix3d& covariance) {
  Stretch& s = current_;
  if (s.frames == 0) s.t0 = t_from;
  s.t1 = t_to;
  const double c = std::cos(s.pose.z()), sn = std::sin(s.pose.z());
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity(), G = Eigen::Matrix3d::Identity();
  F(0, 2) = -sn * d.x - c * d.y;
  F(1, 2) = c * d.x - sn * d.y;
  G.topLeftCorner<2, 2>() << c, -sn, sn, c;
  s.pose += Eigen::Vector3d(c * d.x - sn * d.y, sn * d.x + c * d.y, d.theta);
  s.cov = F * s.cov * F.transpose() + G * covariance * G.transpose();
  ++s.frames;
}

void LostStretchScore::end() {
  if (current_.frames > 0) done_.push_back(current_);
  current_ = Stretch{};
}

LostStretchScore::Scored LostStretchScore::score(
    const std::function<std::optional<Pose2>(double)>& truth, int min_frames) const {
  Scored out;
  std::vector<Stretch> all = done_;
  if (current_.frames > 0) all.push_back(current_);
  for (const Stretch& s : all) {
    if (s.frames < min_frames) continue;
    const auto a = truth(s.t0), b = truth(s.t1);
    if (!a || !b) continue;
    const double c = std::cos(a->theta), sn = std::sin(a->theta);
    const double dx = b->x - a->x, dy = b->y - a->y;
    Eigen::Vector3d e = s.pose - Eigen::Vector3d(c * dx + sn * dy, -sn * dx + c * dy, b->theta - a->theta);
    e.z() = std::remainder(e.z(), 2 * M_PI);
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(s.cov);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) continue;
    out.nees.push_back(e.dot(ldlt.solve(e)));
    out.errors_m.push_back(e.head<2>().norm());
  }
  return out;
}

}  // namespace wisp::vision
