#include "sim_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::sim {
namespace {

using O = SimOptions;

// Long by design: the options' table, one binding a key; split, the table would scatter.
const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .structured("world.waypoints", ValueType::kList, "[[0, 0], [20, 0], [20, 10], [0, 10]]",
                  "m", "Loop of [x, y] waypoints the robot visits in order, returning to the first.")
      .optional_path("world.file",
                     "World YAML (walls, textures, lights, occluders, APs; see README.md). Without "
                     "it the world is an open plane with no walls and no APs.",
                     [](O& o) -> std::optional<std::string>& { return o.world_file; })
      .number("robot.speed_mps", "m/s", 0.01, 20, "Forward speed.",
              [](O& o) -> double& { return o.path.speed_mps; })
      .number("robot.turn_rate_rps", "rad/s", 0.01, 20, "Turn rate at waypoints.",
              [](O& o) -> double& { return o.path.turn_rate_rps; })
      .integer("robot.laps", "", 1, 1000, "Laps of the loop.",
               [](O& o) -> int& { return o.laps; })
      .number("robot.max_duration_s", "s", 0, 1e7,
              "Stops the run after this much robot time (0: when the last lap ends).",
              [](O& o) -> double& { return o.max_duration_s; })
      .number("odometry.rate_hz", "Hz", 1, 1000, "Wheel odometry rate.",
              [](O& o) -> double& { return o.odometry_rate_hz; })
      .number("odometry.noise_trans", "m/sqrt(m)", 0, 1,
              "Distance error: standard deviation after 1 m driven (a random walk).",
              [](O& o) -> double& { return o.odometry.noise_trans; })
      .number("odometry.noise_rot", "rad/sqrt(rad)", 0, 1,
              "Heading error: standard deviation after turning 1 rad (a random walk).",
              [](O& o) -> double& { return o.odometry.noise_rot; })
      .number("odometry.noise_rot_per_m", "rad/sqrt(m)", 0, 1,
              "Heading error: standard deviation after 1 m driven (a random walk).",
              [](O& o) -> double& { return o.odometry.noise_rot_per_m; })
      .number("odometry.scale_bias", "", -0.5, 0.5,
              "Systematic distance error as a fraction (0.01: the wheels report 1% too far).",
              [](O& o) -> double& { return o.odometry.scale_bias; })
      .number("odometry.yaw_bias_per_m", "rad/m", -1, 1,
              "Systematic heading drift per metre driven (unequal wheel radii).",
              [](O& o) -> double& { return o.odometry.yaw_bias_per_m; })
      .integer("beacons.count", "", 0, 10000,
               "Number of beacons placed uniformly at random around the loop (ignored when "
               "beacons.positions is set).",
               [](O& o) -> int& { return o.beacon_count; })
      .number("beacons.margin_m", "m", 0, 1000,
              "Random beacons lie in the loop's bounding box grown by this margin.",
              [](O& o) -> double& { return o.beacon_margin_m; })
      .structured("beacons.positions", ValueType::kList, "[]", "m",
                  "Explicit beacon positions as [x, y]; ids are b0, b1, ...")
      .flag("range.enabled", "Yield the `range` stream.", [](O& o) -> bool& { return o.range; })
      .number("range.rate_hz", "Hz", 0.01, 1000, "Rate of range scans.",
              [](O& o) -> double& { return o.range_rate_hz; })
      .number("range.sigma_m", "m", 0, 100, "Range noise standard deviation.",
              [](O& o) -> double& { return o.range_sigma_m; })
      .number("range.max_range_m", "m", 0, 1e6, "Beacons further away are not heard.",
              [](O& o) -> double& { return o.range_max_m; })
      .number("range.dropout", "", 0, 1, "Probability that a reading is lost.",
              [](O& o) -> double& { return o.range_dropout; })
      .number("groundtruth.rate_hz", "Hz", 0.01, 1000,
              "Rate of ground-truth samples (at most the odometry rate; they are taken at "
              "odometry times, so every pose of the estimate has a ground-truth match).",
              [](O& o) -> double& { return o.groundtruth_rate_hz; })
      .flag("groundtruth.at_frames", "Also yield ground truth at every camera frame time.",
            [](O& o) -> bool& { return o.groundtruth_at_frames; })
      .integer("groundtruth.survey_laps", "laps", 0, 1000,
               "A site survey: the ground truth of the first this many laps (at the odometry "
               "times of groundtruth.rate_hz) is also yielded on stream `survey_pose`, so that "
               "wifi_rssi with pose_source groundtruth and survey_stream survey_pose maps the "
               "scans of those laps from true poses and tracks the rest. 0: no such stream. "
               "At most robot.laps.",
               [](O& o) -> int& { return o.survey_laps; })
      .flag("wifi.enabled", "Yield the `wifi` stream (WifiScan).",
            [](O& o) -> bool& { return o.wifi; })
      .number("wifi.rate_hz", "Hz", 0.01, 100, "Scan rate.",
              [](O& o) -> double& { return o.wifi_rate_hz; })
      .number("wifi.latency_s", "s", 0, 10,
              "A scan is stamped this long after the position it measured (each reading's "
              "age_s).",
              [](O& o) -> double& { return o.wifi_latency_s; })
      .number("wifi.scan_drop", "", 0, 1, "Probability a whole scan is lost.",
              [](O& o) -> double& { return o.wifi_scan_drop; })
      .number("wifi.reading_drop", "", 0, 1, "Probability an audible AP is missing from a scan.",
              [](O& o) -> double& { return o.wifi_reading_drop; })
      .number("wifi.noise_sigma_db", "dB", 0, 50, "White noise of one reading.",
              [](O& o) -> double& { return o.radio.noise_sigma_db; })
      .number("wifi.shadowing_sigma_db", "dB", 0, 50,
              "Std of each AP's spatially correlated shadowing field (0: off).",
              [](O& o) -> double& { return o.radio.shadowing_sigma_db; })
      .number("wifi.correlation_m", "m", 0.01, 1000, "Correlation length of the shadowing field.",
              [](O& o) -> double& { return o.radio.correlation_m; })
      .number("wifi.wall_loss_db", "dB", 0, 100,
              "Attenuation per wall crossed (a wall's loss_db wins; 0: off).",
              [](O& o) -> double& { return o.radio.wall_loss_db; })
      .number("wifi.floor_dbm", "dBm", -200, 0, "Weaker readings are not reported.",
              [](O& o) -> double& { return o.radio.floor_dbm; })
      .number("wifi.antenna_height_m", "m", 0, 100, "Receiver height.",
              [](O& o) -> double& { return o.radio.antenna_height_m; })
      .flag("camera.enabled", "Yield the `rgbd` stream (RgbdFrame).",
            [](O& o) -> bool& { return o.camera; })
      .number("camera.rate_hz", "Hz", 0.01, 1000, "Frame rate.",
              [](O& o) -> double& { return o.camera_rate_hz; })
      .integer("camera.width", "px", 16, 8192, "Image width.",
               [](O& o) -> int& { return o.camera_options.width; })
      .integer("camera.height", "px", 16, 8192, "Image height.",
               [](O& o) -> int& { return o.camera_options.height; })
      .optional_number("camera.fx", "px", "Focal length (default 525·width/640).",
                       [](O& o) -> std::optional<double>& { return o.fx; })
      .optional_number("camera.fy", "px", "Focal length (default = fx).",
                       [](O& o) -> std::optional<double>& { return o.fy; })
      .optional_number("camera.cx", "px", "Principal point (default (width−1)/2).",
                       [](O& o) -> std::optional<double>& { return o.cx; })
      .optional_number("camera.cy", "px", "Principal point (default (height−1)/2).",
                       [](O& o) -> std::optional<double>& { return o.cy; })
      .number("camera.height_m", "m", 0.01, 100,
              "Optical centre above the floor (the camera looks along the robot's heading).",
              [](O& o) -> double& { return o.camera_options.height_m; })
      .written_as_decimal()
      .number("camera.min_range_m", "m", 0, 100, "Depth holes nearer than this.",
              [](O& o) -> double& { return o.camera_options.min_range_m; })
      .number("camera.max_range_m", "m", 0.1, 60, "Depth holes further than this.",
              [](O& o) -> double& { return o.camera_options.max_range_m; })
      .number("camera.noise_sigma", "levels", 0, 100,
              "Colour noise std, intensity levels of 255.",
              [](O& o) -> double& { return o.camera_options.noise_sigma; })
      .number("camera.depth_noise_a", "m", 0, 1,
              "Depth noise σ(z) = a + b·(z − 0.4 m)²: the constant part.",
              [](O& o) -> double& { return o.camera_options.depth_noise_a; })
      .number("camera.depth_noise_b", "1/m", 0, 1,
              "Depth noise σ(z) = a + b·(z − 0.4 m)²: the growth with range.",
              [](O& o) -> double& { return o.camera_options.depth_noise_b; })
      .number("camera.grazing_cos", "", 0, 1,
              "Depth holes where the cosine of the incidence angle is below this.",
              [](O& o) -> double& { return o.camera_options.grazing_cos; })
      .number("camera.ambient", "", 0, 1,
              "Share of the light that does not depend on the incidence angle.",
              [](O& o) -> double& { return o.camera_options.ambient; })
      .choice("camera.color_format", {"rgb", "bgr"}, "Byte order of the colour image.",
              [](O& o) -> std::string& { return o.color_format; })
      .number("camera.texels_per_m", "1/m", 10, 2000, "Wall texture resolution.",
              [](O& o) -> double& { return o.camera_options.wall_px_per_m; })
      .optional_path("export.dir",
                     "Writes the samples to this folder as they are yielded (what `wisp "
                     "simulate` sets): TUM-style rgb/, depth/, rgb.txt, depth.txt, "
                     "groundtruth.txt; odometry.csv, wifi.csv, range.csv, aps.csv, world.yaml, "
                     "world.svg, contact_sheet.png.",
                     [](O& o) -> std::optional<std::string>& { return o.export_dir; })
      .integer("export.png_compression", "", 0, 9,
               "zlib level of the exported PNGs (1 fast .. 9 small).",
               [](O& o) -> int& { return o.exports.png_compression; })
      .integer("export.contact_frames", "", 0, 100,
               "Frames shown in contact_sheet.png, evenly spaced in time.",
               [](O& o) -> int& { return o.exports.contact_frames; })
      .text("stream_prefix",
            "Prefix of the stream names (odom, range, groundtruth, wifi, rgbd), to run two "
            "simulators.",
            [](O& o) -> std::string& { return o.stream_prefix; });
  return b;
}

}  // namespace

Schema sim_schema() { return binding().schema(); }

SimOptions read_sim_options(const Config& c) {
  SimOptions o = binding().read(c);
  o.path.laps = o.laps;
  o.radio.reading_drop = o.wifi_reading_drop;
  CameraOptions& cam = o.camera_options;
  cam.fx = o.fx ? *o.fx : 525.0 * cam.width / 640.0;
  cam.fy = o.fy ? *o.fy : cam.fx;
  cam.cx = o.cx ? *o.cx : (cam.width - 1) / 2.0;
  cam.cy = o.cy ? *o.cy : (cam.height - 1) / 2.0;
  cam.bgr = o.color_format == "bgr";
  if (o.export_dir) o.exports.dir = *o.export_dir;
  return o;
}

}  // namespace wisp::sim
