#include "odometry_model.hpp"

#include <cmath>

namespace wisp::sim {

const Pose2& OdometryModel::step(const Pose2& from, const Pose2& to, std::mt19937_64& rng) {
  const Pose2 inc = from.between(to);
  const double ds = std::hypot(inc.x, inc.y);
  distance_m_ += ds;
  // Random-walk errors: variances grow linearly with distance driven and angle turned.
  const double s_noise = noise_.noise_trans * std::sqrt(ds);
  const double r_noise = std::sqrt(noise_.noise_rot * noise_.noise_rot * std::abs(inc.theta) +
                                   noise_.noise_rot_per_m * noise_.noise_rot_per_m * ds);
  const double scale = (ds > 0 ? 1.0 + s_noise / ds * gauss_(rng) : 1.0) + noise_.scale_bias;
  const double dtheta = inc.theta + r_noise * gauss_(rng) + noise_.yaw_bias_per_m * ds;
  pose_ = pose_.compose(Pose2(inc.x * scale, inc.y * scale, dtheta));
  return pose_;
}

}  // namespace wisp::sim
