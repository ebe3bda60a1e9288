#include "odometry_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::odometry {
namespace {

using O = OdometryOptions;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .number("noise_trans", "m/sqrt(m)", 0, 10,
              "Distance error: standard deviation after 1 m driven (variance grows linearly).",
              [](O& o) -> double& { return o.noise_trans; })
      .number("noise_rot", "rad/sqrt(rad)", 0, 10,
              "Heading error: standard deviation after turning 1 rad.",
              [](O& o) -> double& { return o.noise_rot; })
      .number("noise_rot_per_m", "rad/sqrt(m)", 0, 10,
              "Heading error: standard deviation after 1 m driven.",
              [](O& o) -> double& { return o.noise_rot_per_m; })
      .number("min_sigma_m", "m", 1e-9, 10,
              "Floor of the translation standard deviation of one increment (keeps the "
              "covariance invertible when standing still).",
              [](O& o) -> double& { return o.min_sigma_m; })
      .number("min_sigma_rad", "rad", 1e-9, 10,
              "Floor of the rotation standard deviation of one increment.",
              [](O& o) -> double& { return o.min_sigma_rad; })
      .integer("every_n", "samples", 1, 100000,
               "Emit one measurement every n odometry samples (the motion in between is "
               "composed).",
               [](O& o) -> int& { return o.every_n; });
  return b;
}

}  // namespace

Schema odometry_schema() { return binding().schema(); }

OdometryOptions read_odometry_options(const Config& c) { return binding().read(c); }

}  // namespace wisp::odometry
