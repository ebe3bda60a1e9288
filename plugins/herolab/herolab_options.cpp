#include "herolab_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::herolab {
namespace {

using O = HerolabOptions;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .path("file", "A datalog, e.g. ../shared/data/wifi/herolab-robot/Dataset1.datalog.",
            [](O& o) -> std::string& { return o.file; })
      .required()
      .choice("role", {"map", "test", "both"},
              "Where the ground-truth pose of each scan goes: map (survey_pose), test "
              "(groundtruth) or both.",
              [](O& o) -> std::string& { return o.role; })
      .choice("rssi", {"raw", "filtered"},
              "raw: the *_level_a columns (dBm). filtered: the *_level columns, a filtered "
              "signal level 0-100 (not dBm), mapped to dBm by filtered_scale_db and "
              "filtered_offset_dbm; level 0 is not heard.",
              [](O& o) -> std::string& { return o.rssi; })
      .number("filtered_scale_db", "dB", 0, 10,
              "dBm per level step (default: least-squares fit of raw on filtered over Datasets "
              "1-7).",
              [](O& o) -> double& { return o.filtered_scale_db; })
      .number("filtered_offset_dbm", "dBm", -200, 0, "dBm of level 0 in the filtered mapping.",
              [](O& o) -> double& { return o.filtered_offset_dbm; })
      .integers("antennas", "",
                "Antennas to yield: 1 upper left, 2 upper right, 3 lower left, 4 lower right, "
                "5 centre.",
                [](O& o) -> std::vector<int64_t>& { return o.antennas; })
      .range(1, 5)
      .flag("odom.enabled", "Yield the `odom` stream.", [](O& o) -> bool& { return o.odom; })
      .number("odom.noise_trans", "m/sqrt(m)", 0, 1,
              "Odometry distance error: standard deviation after 1 m driven (a random walk).",
              [](O& o) -> double& { return o.odom_noise_trans; })
      .number("odom.noise_rot", "rad/sqrt(rad)", 0, 1,
              "Odometry heading error: standard deviation after turning 1 rad (a random walk).",
              [](O& o) -> double& { return o.odom_noise_rot; })
      .number("odom.noise_rot_per_m", "rad/sqrt(m)", 0, 1,
              "Odometry heading error: standard deviation after 1 m driven (a random walk).",
              [](O& o) -> double& { return o.odom_noise_rot_per_m; })
      .text("stream_prefix", "Prefix of the stream names (wifi, survey_pose, groundtruth, odom).",
            [](O& o) -> std::string& { return o.stream_prefix; });
  return b;
}

}  // namespace

Schema herolab_schema() { return binding().schema(); }

HerolabOptions read_herolab_options(const Config& c) { return binding().read(c); }

}  // namespace wisp::herolab
