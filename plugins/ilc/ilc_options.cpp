#include "ilc_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::ilc {
namespace {

using O = IlcOptions;
using Strings = std::vector<std::string>;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .path("path",
            "Folder of ILC path files (*.txt), one walk a file, e.g. "
            "../shared/data/wifi/ilc-site2-F4/path_data_files.",
            [](O& o) -> std::string& { return o.path; })
      .required()
      .strings("map_walks",
               "Walks to map from (file names or 0-based indices in sorted file-name order), in "
               "run order; empty: every walk not in test_walks.",
               [](O& o) -> Strings& { return o.walks.map_walks; })
      .strings("test_walks",
               "Walks to evaluate on (names or indices); their poses go to `groundtruth`.",
               [](O& o) -> Strings& { return o.walks.test_walks; })
      .integer("test_every", "walks", 0, 1e6,
               "Every n-th walk in sorted file-name order (indices 0, n, 2n, ...) is a test "
               "walk, on any floor; 0: off. Not with test_walks.",
               [](O& o) -> int& { return o.walks.test_every; })
      .integer("leave_out", "", -1, 1e6,
               "Index of the single test walk, the rest map (leave-one-walk-out); -1: off. Not "
               "with map_walks/test_walks.",
               [](O& o) -> int& { return o.walks.leave_out; })
      .strings("exclude", "Walks left out of the run entirely.",
               [](O& o) -> Strings& { return o.walks.exclude; })
      .number("walk_gap_s", "s", 0, 1e6,
              "Each walk after the first is shifted in time to start this long after the "
              "previous one ends.",
              [](O& o) -> double& { return o.walk_gap_s; })
      .number("max_age_s", "s", 0, 1e12,
              "Readings whose AP was last seen longer than this before the scan are cached "
              "results (about a third are older than 10 s) and are dropped; a large value keeps "
              "them all.",
              [](O& o) -> double& { return o.path_file.max_age_s; })
      .optional_path("floor_info",
                     "floor_info.json of the floor, for floor_width_m/floor_height_m in metrics; "
                     "default: <path>/../floor_info.json when it exists.",
                     [](O& o) -> std::optional<std::string>& { return o.floor_info; })
      .text("stream_prefix",
            "Prefix of the stream names (wifi, survey_pose, groundtruth, odom, imu, waypoint), "
            "to run two sources.",
            [](O& o) -> std::string& { return o.stream_prefix; })
      .choice("imu", {"all", "test", "none"},
              "Yield the `imu` stream (ImuSample: accelerometer, gyroscope, rotation vector "
              "merged by time) from the IMU lines within each walk's waypoints' span: of `all` "
              "walks, of the `test` walks only (the mapping walks' motion is their survey), or "
              "`none`.",
              [](O& o) -> std::string& { return o.imu; })
      .flag("waypoint_stream",
            "Also yield each test walk's waypoints, as written, on `waypoint` "
            "(GroundTruthSample): the truth at the times it was recorded, for scoring there "
            "(evaluation.groundtruth_streams: [waypoint]) instead of at the interpolated scans.",
            [](O& o) -> bool& { return o.waypoint_stream; })
      .flag("odometry.enabled",
            "Yield the `odom` stream: odometry EMULATED FROM THE GROUND TRUTH, at rate_hz and at "
            "every scan. For experiments only: the phone's own motion is the `imu` stream "
            "(plugins/pdr).",
            [](O& o) -> bool& { return o.odometry; })
      .number("odometry.rate_hz", "Hz", 0.01, 1000,
              "Rate of the emulated odometry within a walk (plus one sample at each scan time).",
              [](O& o) -> double& { return o.odometry_rate_hz; })
      .number("odometry.noise_trans", "m/sqrt(m)", 0, 10,
              "Distance error: standard deviation after 1 m walked (a random walk); 0 with the "
              "other two: the odometry is the ground truth.",
              [](O& o) -> double& { return o.odometry_noise.trans; })
      .number("odometry.noise_rot", "rad/sqrt(rad)", 0, 10,
              "Heading error: standard deviation after turning 1 rad (a random walk).",
              [](O& o) -> double& { return o.odometry_noise.rot; })
      .number("odometry.noise_rot_per_m", "rad/sqrt(m)", 0, 10,
              "Heading error: standard deviation after 1 m walked (a random walk).",
              [](O& o) -> double& { return o.odometry_noise.rot_per_m; })
      .optional_path("reference_map",
                     "An aps.csv (wifi_rssi save_map format) whose AP positions are reported as "
                     "the ground-truth landmarks, for an AP-map error: ILC publishes no AP "
                     "positions, so this is a reference (e.g. mapped from every walk's ground "
                     "truth), not truth.",
                     [](O& o) -> std::optional<std::string>& { return o.reference_map; });
  return b;
}

}  // namespace

Schema ilc_schema() { return binding().schema(); }

IlcOptions read_ilc_options(const Config& c) { return binding().read(c); }

}  // namespace wisp::ilc
