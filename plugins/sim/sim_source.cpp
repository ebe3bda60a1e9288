// The simulator source: a robot driving laps of a waypoint loop, in an open plane with range
// beacons (the 2-D range-only setup) or inside a world file's floor plan with WiFi access
// points and an RGB-D camera. Yields wheel odometry, range scans, WiFi scans, RGB-D frames and
// ground truth. Light samples are computed up front; frames are rendered when asked for.
// Every draw comes from the instance seed (one stream per concern, so enabling the camera
// does not change the odometry), hence a config gives the same samples byte for byte.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>

#include "export.hpp"
#include "lighting.hpp"
#include "odometry_model.hpp"
#include "radio.hpp"
#include "renderer.hpp"
#include "trajectory.hpp"
#include "wisp/error.hpp"
#include "wisp/source.hpp"
#include "world.hpp"

namespace wisp::sim {

class SimSource : public Source {
 public:
  static Schema schema() {
    Schema s;
    s.add("world.waypoints", ValueType::kList, "[[0, 0], [20, 0], [20, 10], [0, 10]]", "m",
          "Loop of [x, y] waypoints the robot visits in order, returning to the first.");
    s.optional("world.file", ValueType::kPath, "",
               "World YAML (walls, textures, lights, occluders, APs; see README.md). Without "
               "it the world is an open plane with no walls and no APs.");
    s.add("robot.speed_mps", ValueType::kDouble, "0.5", "m/s", "Forward speed.").range(0.01, 20);
    s.add("robot.turn_rate_rps", ValueType::kDouble, "0.5", "rad/s", "Turn rate at waypoints.")
        .range(0.01, 20);
    s.add("robot.laps", ValueType::kInt, "2", "", "Laps of the loop.").range(1, 1000);
    s.add("robot.max_duration_s", ValueType::kDouble, "0", "s",
          "Stops the run after this much robot time (0: when the last lap ends).")
        .range(0, 1e7);
    s.add("odometry.rate_hz", ValueType::kDouble, "50", "Hz", "Wheel odometry rate.")
        .range(1, 1000);
    s.add("odometry.noise_trans", ValueType::kDouble, "0.02", "m/sqrt(m)",
          "Distance error: standard deviation after 1 m driven (a random walk).")
        .range(0, 1);
    s.add("odometry.noise_rot", ValueType::kDouble, "0.02", "rad/sqrt(rad)",
          "Heading error: standard deviation after turning 1 rad (a random walk).")
        .range(0, 1);
    s.add("odometry.noise_rot_per_m", ValueType::kDouble, "0.005", "rad/sqrt(m)",
          "Heading error: standard deviation after 1 m driven (a random walk).")
        .range(0, 1);
    s.add("odometry.scale_bias", ValueType::kDouble, "0", "",
          "Systematic distance error as a fraction (0.01: the wheels report 1% too far).")
        .range(-0.5, 0.5);
    s.add("odometry.yaw_bias_per_m", ValueType::kDouble, "0", "rad/m",
          "Systematic heading drift per metre driven (unequal wheel radii).")
        .range(-1, 1);
    s.add("beacons.count", ValueType::kInt, "6", "",
          "Number of beacons placed uniformly at random around the loop (ignored when "
          "beacons.positions is set).")
        .range(0, 10000);
    s.add("beacons.margin_m", ValueType::kDouble, "3", "m",
          "Random beacons lie in the loop's bounding box grown by this margin.")
        .range(0, 1000);
    s.add("beacons.positions", ValueType::kList, "[]", "m",
          "Explicit beacon positions as [x, y]; ids are b0, b1, ...");
    s.add("range.enabled", ValueType::kBool, "true", "", "Yield the `range` stream.");
    s.add("range.rate_hz", ValueType::kDouble, "2", "Hz", "Rate of range scans.").range(0.01, 1000);
    s.add("range.sigma_m", ValueType::kDouble, "0.1", "m", "Range noise standard deviation.")
        .range(0, 100);
    s.add("range.max_range_m", ValueType::kDouble, "30", "m", "Beacons further away are not heard.")
        .range(0, 1e6);
    s.add("range.dropout", ValueType::kDouble, "0", "", "Probability that a reading is lost.")
        .range(0, 1);
    s.add("groundtruth.rate_hz", ValueType::kDouble, "50", "Hz",
          "Rate of ground-truth samples (at most the odometry rate; they are taken at odometry "
          "times, so every pose of the estimate has a ground-truth match).")
        .range(0.01, 1000);
    s.add("groundtruth.at_frames", ValueType::kBool, "true", "",
          "Also yield ground truth at every camera frame time.");
    s.add("wifi.enabled", ValueType::kBool, "false", "", "Yield the `wifi` stream (WifiScan).");
    s.add("wifi.rate_hz", ValueType::kDouble, "1", "Hz", "Scan rate.").range(0.01, 100);
    s.add("wifi.latency_s", ValueType::kDouble, "0.3", "s",
          "A scan is stamped this long after the position it measured (each reading's age_s).")
        .range(0, 10);
    s.add("wifi.scan_drop", ValueType::kDouble, "0.02", "", "Probability a whole scan is lost.")
        .range(0, 1);
    s.add("wifi.reading_drop", ValueType::kDouble, "0.05", "",
          "Probability an audible AP is missing from a scan.")
        .range(0, 1);
    s.add("wifi.noise_sigma_db", ValueType::kDouble, "2", "dB", "White noise of one reading.")
        .range(0, 50);
    s.add("wifi.shadowing_sigma_db", ValueType::kDouble, "4", "dB",
          "Std of each AP's spatially correlated shadowing field (0: off).")
        .range(0, 50);
    s.add("wifi.correlation_m", ValueType::kDouble, "3", "m",
          "Correlation length of the shadowing field.")
        .range(0.01, 1000);
    s.add("wifi.wall_loss_db", ValueType::kDouble, "3", "dB",
          "Attenuation per wall crossed (a wall's loss_db wins; 0: off).")
        .range(0, 100);
    s.add("wifi.floor_dbm", ValueType::kDouble, "-95", "dBm", "Weaker readings are not reported.")
        .range(-200, 0);
    s.add("wifi.antenna_height_m", ValueType::kDouble, "0.5", "m", "Receiver height.")
        .range(0, 100);
    s.add("camera.enabled", ValueType::kBool, "false", "", "Yield the `rgbd` stream (RgbdFrame).");
    s.add("camera.rate_hz", ValueType::kDouble, "15", "Hz", "Frame rate.").range(0.01, 1000);
    s.add("camera.width", ValueType::kInt, "640", "px", "Image width.").range(16, 8192);
    s.add("camera.height", ValueType::kInt, "480", "px", "Image height.").range(16, 8192);
    s.optional("camera.fx", ValueType::kDouble, "px", "Focal length (default 525·width/640).");
    s.optional("camera.fy", ValueType::kDouble, "px", "Focal length (default = fx).");
    s.optional("camera.cx", ValueType::kDouble, "px", "Principal point (default (width−1)/2).");
    s.optional("camera.cy", ValueType::kDouble, "px", "Principal point (default (height−1)/2).");
    s.add("camera.height_m", ValueType::kDouble, "1.0", "m",
          "Optical centre above the floor (the camera looks along the robot's heading).")
        .range(0.01, 100);
    s.add("camera.min_range_m", ValueType::kDouble, "0.4", "m", "Depth holes nearer than this.")
        .range(0, 100);
    s.add("camera.max_range_m", ValueType::kDouble, "8", "m", "Depth holes further than this.")
        .range(0.1, 60);
    s.add("camera.noise_sigma", ValueType::kDouble, "2", "levels",
          "Colour noise std, intensity levels of 255.")
        .range(0, 100);
    s.add("camera.depth_noise_a", ValueType::kDouble, "0.0012", "m",
          "Depth noise σ(z) = a + b·(z − 0.4 m)²: the constant part.")
        .range(0, 1);
    s.add("camera.depth_noise_b", ValueType::kDouble, "0.0019", "1/m",
          "Depth noise σ(z) = a + b·(z − 0.4 m)²: the growth with range.")
        .range(0, 1);
    s.add("camera.grazing_cos", ValueType::kDouble, "0.15", "",
          "Depth holes where the cosine of the incidence angle is below this.")
        .range(0, 1);
    s.add("camera.ambient", ValueType::kDouble, "0.45", "",
          "Share of the light that does not depend on the incidence angle.")
        .range(0, 1);
    s.add("camera.color_format", ValueType::kEnum, "rgb", "", "Byte order of the colour image.")
        .one_of({"rgb", "bgr"});
    s.add("camera.texels_per_m", ValueType::kDouble, "200", "1/m",
          "Wall texture resolution.")
        .range(10, 2000);
    s.optional("export.dir", ValueType::kPath, "",
               "Writes the samples to this folder as they are yielded (what `wisp simulate` "
               "sets): TUM-style rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt; "
               "odometry.csv, wifi.csv, range.csv, aps.csv, world.yaml, world.svg, "
               "contact_sheet.png.");
    s.add("export.png_compression", ValueType::kInt, "1", "",
          "zlib level of the exported PNGs (1 fast .. 9 small).")
        .range(0, 9);
    s.add("export.contact_frames", ValueType::kInt, "12", "",
          "Frames shown in contact_sheet.png, evenly spaced in time.")
        .range(0, 100);
    s.add("stream_prefix", ValueType::kString, "", "",
          "Prefix of the stream names (odom, range, groundtruth, wifi, rgbd), to run two "
          "simulators.");
    return s;
  }

  explicit SimSource(const Config& config) : rng_(config.seed()) {
    WaypointPath path;
    path.waypoints = read_points(config, "world.waypoints");
    if (path.waypoints.size() < 2)
      config.fail("world.waypoints", "expected at least 2 waypoints, found " +
                                         std::to_string(path.waypoints.size()));
    path.speed_mps = config.get_double("robot.speed_mps");
    path.turn_rate_rps = config.get_double("robot.turn_rate_rps");
    path.laps = static_cast<int>(config.get_int("robot.laps"));
    const std::string prefix = config.get_string("stream_prefix");
    odom_stream_ = prefix + "odom";
    range_stream_ = prefix + "range";
    gt_stream_ = prefix + "groundtruth";
    wifi_stream_ = prefix + "wifi";
    rgbd_stream_ = prefix + "rgbd";
    odom_rate_ = config.get_double("odometry.rate_hz");
    range_rate_ = config.get_double("range.rate_hz");
    gt_rate_ = config.get_double("groundtruth.rate_hz");
    wifi_rate_ = config.get_double("wifi.rate_hz");
    camera_rate_ = config.get_double("camera.rate_hz");
    range_on_ = config.get_bool("range.enabled");
    wifi_on_ = config.get_bool("wifi.enabled");
    camera_on_ = config.get_bool("camera.enabled");

    const uint64_t seed = config.seed();
    world_ = std::make_unique<World>(
        config.has("world.file") ? load_world_file(config.get_path("world.file"),
                                                   derive_seed(seed, "world"))
                                 : empty_world(derive_seed(seed, "world")));
    path_ = std::make_unique<PathModel>(path);
    end_t_ = path_->duration();
    if (config.get_double("robot.max_duration_s") > 0)
      end_t_ = std::min(end_t_, config.get_double("robot.max_duration_s"));

    place_beacons(config, path.waypoints);
    std::vector<Pose2> truth = sample_path(path, 1.0 / odom_rate_);
    const size_t ticks = static_cast<size_t>(std::floor(end_t_ * odom_rate_ + 1e-9)) + 1;
    if (truth.size() > ticks) truth.resize(ticks);
    simulate_odometry(config, truth);
    if (wifi_on_) simulate_wifi(config, seed);
    if (camera_on_) schedule_camera(config, seed);
    std::stable_sort(light_.begin(), light_.end(),
                     [](const Sample& a, const Sample& b) { return a.t < b.t; });

    if (config.has("export.dir")) {
      ExportOptions e;
      e.dir = config.get_path("export.dir");
      e.png_compression = static_cast<int>(config.get_int("export.png_compression"));
      e.contact_frames = static_cast<int>(config.get_int("export.contact_frames"));
      std::vector<Eigen::Vector2d> beacons;
      for (const auto& b : beacons_) beacons.push_back(b.second);
      exporter_ = std::make_unique<Exporter>(e, *world_, truth, beacons, frame_times_.size());
    }
  }

  std::vector<StreamInfo> streams() const override {
    std::vector<StreamInfo> out{{odom_stream_, payload_index_of<OdometrySample>(), odom_rate_}};
    if (range_on_) out.push_back({range_stream_, payload_index_of<RangeScan>(), range_rate_});
    out.push_back({gt_stream_, payload_index_of<GroundTruthSample>(), gt_rate_});
    if (wifi_on_) out.push_back({wifi_stream_, payload_index_of<WifiScan>(), wifi_rate_});
    if (camera_on_) out.push_back({rgbd_stream_, payload_index_of<RgbdFrame>(), camera_rate_});
    return out;
  }

  std::optional<Sample> next() override {
    std::optional<Sample> s;
    const bool frame_due = next_frame_ < frame_times_.size() &&
                           (next_light_ >= light_.size() ||
                            frame_times_[next_frame_] < light_[next_light_].t);
    if (frame_due)
      s = render(next_frame_++);
    else if (next_light_ < light_.size())
      s = light_[next_light_++];
    if (exporter_) {
      if (s)
        exporter_->write(*s);
      else
        exporter_->finish();
    }
    return s;
  }

  void stop() override {
    if (exporter_) exporter_->finish();
  }

  std::optional<size_t> size_hint() const override {
    return light_.size() + frame_times_.size();
  }

  std::vector<MarkedSpan> marked_spans() const override {
    if (!world_) return {};
    return hard_stretches(*world_, [this](double t) { return path_->at(t); }, end_t_);
  }

  std::vector<LandmarkEstimate> groundtruth_landmarks() const override {
    std::vector<LandmarkEstimate> out;
    for (const auto& b : beacons_) {
      LandmarkEstimate l;
      l.id = b.first;
      l.position = Eigen::Vector3d(b.second.x(), b.second.y(), 0.0);
      out.push_back(l);
    }
    if (wifi_on_) {
      for (const AccessPoint& ap : world_->aps) {
        LandmarkEstimate l;
        l.id = ap.bssid;
        l.position = ap.position;
        l.p0_dbm = ap.p0_dbm;
        l.eta = ap.eta;
        l.sigma_db = noise_sigma_db_;
        out.push_back(l);
      }
    }
    return out;
  }

  Metrics metrics() const override {
    Metrics m{{"samples", static_cast<double>(light_.size() + frame_times_.size())},
              {"beacons", static_cast<double>(beacons_.size())},
              {"duration_s", end_t_},
              {"path_length_m", path_length_m_}};
    if (wifi_on_) {
      m["aps"] = static_cast<double>(world_->aps.size());
      m["wifi_scans"] = static_cast<double>(scans_);
      m["wifi_readings_per_scan"] = scans_ ? static_cast<double>(readings_) / scans_ : 0.0;
    }
    if (camera_on_) {
      m["frames"] = static_cast<double>(next_frame_);
      m["render_ms_mean"] = next_frame_ ? render_s_ * 1000.0 / next_frame_ : 0.0;
    }
    return m;
  }

 private:
  static std::vector<Eigen::Vector2d> read_points(const Config& config, const std::string& key) {
    std::vector<Eigen::Vector2d> out;
    const auto items = config.items(key);
    for (size_t i = 0; i < items.size(); ++i) {
      const ConfigNode* n = items[i].node();
      bool ok = n && n->is_sequence() && n->items.size() == 2;
      double v[2] = {0, 0};
      for (int k = 0; ok && k < 2; ++k) {
        try {
          size_t used = 0;
          v[k] = std::stod(n->items[k].scalar, &used);
          ok = used == n->items[k].scalar.size() && std::isfinite(v[k]);
        } catch (const std::exception&) {
          ok = false;
        }
      }
      if (!ok)
        throw ConfigError(items[i].where().str() + ": " + items[i].path() +
                          ": expected a point [x, y] of two numbers");
      out.emplace_back(v[0], v[1]);
    }
    return out;
  }

  void place_beacons(const Config& config, const std::vector<Eigen::Vector2d>& waypoints) {
    if (!range_on_) return;
    const auto explicit_positions = read_points(config, "beacons.positions");
    if (!explicit_positions.empty()) {
      for (size_t i = 0; i < explicit_positions.size(); ++i)
        beacons_.emplace_back("b" + std::to_string(i), explicit_positions[i]);
      return;
    }
    Eigen::Vector2d lo = waypoints[0], hi = waypoints[0];
    for (const auto& w : waypoints) {
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
    const double margin = config.get_double("beacons.margin_m");
    lo.array() -= margin;
    hi.array() += margin;
    std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y());
    const int count = static_cast<int>(config.get_int("beacons.count"));
    for (int i = 0; i < count; ++i) {
      const double x = ux(rng_);
      const double y = uy(rng_);
      beacons_.emplace_back("b" + std::to_string(i), Eigen::Vector2d(x, y));
    }
  }

  void simulate_odometry(const Config& config, const std::vector<Pose2>& truth) {
    OdometryNoise noise;
    noise.noise_trans = config.get_double("odometry.noise_trans");
    noise.noise_rot = config.get_double("odometry.noise_rot");
    noise.noise_rot_per_m = config.get_double("odometry.noise_rot_per_m");
    noise.scale_bias = config.get_double("odometry.scale_bias");
    noise.yaw_bias_per_m = config.get_double("odometry.yaw_bias_per_m");
    const double sigma_r = config.get_double("range.sigma_m");
    const double max_range = config.get_double("range.max_range_m");
    const double dropout = config.get_double("range.dropout");
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);

    const double dt = 1.0 / odom_rate_;
    OdometryModel odom(noise, truth.front());  // the odometry frame starts at the true start
    long next_range = 0, next_gt = 0;
    for (size_t k = 0; k < truth.size(); ++k) {
      const double t = k * dt;
      if (k > 0) odom.step(truth[k - 1], truth[k], rng_);
      light_.push_back({t, odom_stream_, OdometrySample{Pose3::from_pose2(odom.pose())}});
      if (t + 1e-9 >= next_gt / gt_rate_) {
        light_.push_back({t, gt_stream_, GroundTruthSample{Pose3::from_pose2(truth[k])}});
        gt_times_.push_back(t);
        ++next_gt;
      }
      if (range_on_ && t + 1e-9 >= next_range / range_rate_) {
        RangeScan scan;
        const Eigen::Vector2d p(truth[k].x, truth[k].y);
        for (const auto& b : beacons_) {
          const double r = (b.second - p).norm();
          const double n = gauss(rng_);
          const bool lost = uniform(rng_) < dropout;
          if (r > max_range || lost) continue;
          scan.readings.push_back({b.first, std::max(0.0, r + sigma_r * n)});
        }
        light_.push_back({t, range_stream_, std::move(scan)});
        ++next_range;
      }
    }
    path_length_m_ = odom.distance_m();
  }

  void simulate_wifi(const Config& config, uint64_t seed) {
    RadioOptions o;
    o.wall_loss_db = config.get_double("wifi.wall_loss_db");
    o.shadowing_sigma_db = config.get_double("wifi.shadowing_sigma_db");
    o.correlation_m = config.get_double("wifi.correlation_m");
    o.noise_sigma_db = noise_sigma_db_ = config.get_double("wifi.noise_sigma_db");
    o.floor_dbm = config.get_double("wifi.floor_dbm");
    o.antenna_height_m = config.get_double("wifi.antenna_height_m");
    o.reading_drop = config.get_double("wifi.reading_drop");
    const double latency = config.get_double("wifi.latency_s");
    const double scan_drop = config.get_double("wifi.scan_drop");
    const RadioModel radio(*world_, o, derive_seed(seed, "radio"));
    std::mt19937_64 rng(derive_seed(seed, "wifi"));
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (long k = 0;; ++k) {
      const double t_measured = k / wifi_rate_;
      if (t_measured + latency > end_t_ + 1e-9) break;
      const Pose2 p = path_->at(t_measured);
      const bool lost = u01(rng) < scan_drop;
      WifiScan scan = radio.scan({p.x, p.y}, latency, rng);
      if (lost) continue;
      ++scans_;
      readings_ += scan.readings.size();
      light_.push_back({t_measured + latency, wifi_stream_, std::move(scan)});
    }
  }

  void schedule_camera(const Config& config, uint64_t seed) {
    CameraOptions o;
    o.width = static_cast<int>(config.get_int("camera.width"));
    o.height = static_cast<int>(config.get_int("camera.height"));
    o.fx = config.has("camera.fx") ? config.get_double("camera.fx") : 525.0 * o.width / 640.0;
    o.fy = config.has("camera.fy") ? config.get_double("camera.fy") : o.fx;
    o.cx = config.has("camera.cx") ? config.get_double("camera.cx") : (o.width - 1) / 2.0;
    o.cy = config.has("camera.cy") ? config.get_double("camera.cy") : (o.height - 1) / 2.0;
    o.height_m = config.get_double("camera.height_m");
    if (o.height_m >= world_->wall_height_m)
      config.fail("camera.height_m", "expected below the wall height (" +
                                         std::to_string(world_->wall_height_m) + " m)");
    o.min_range_m = config.get_double("camera.min_range_m");
    o.max_range_m = config.get_double("camera.max_range_m");
    o.noise_sigma = config.get_double("camera.noise_sigma");
    o.depth_noise_a = config.get_double("camera.depth_noise_a");
    o.depth_noise_b = config.get_double("camera.depth_noise_b");
    o.grazing_cos = config.get_double("camera.grazing_cos");
    o.ambient = config.get_double("camera.ambient");
    o.bgr = config.get_string("camera.color_format") == "bgr";
    o.wall_px_per_m = config.get_double("camera.texels_per_m");
    renderer_ = std::make_unique<Renderer>(*world_, o, derive_seed(seed, "camera"));
    const bool gt_at_frames = config.get_bool("groundtruth.at_frames");
    size_t g = 0;
    for (long k = 0;; ++k) {
      const double t = k / camera_rate_;
      if (t > end_t_ + 1e-9) break;
      frame_times_.push_back(t);
      if (!gt_at_frames) continue;
      while (g < gt_times_.size() && gt_times_[g] < t - 1e-9) ++g;
      if (g < gt_times_.size() && std::abs(gt_times_[g] - t) < 1e-9) continue;  // already one
      light_.push_back({t, gt_stream_, GroundTruthSample{Pose3::from_pose2(path_->at(t))}});
    }
  }

  Sample render(size_t index) {
    const auto start = std::chrono::steady_clock::now();
    const double t = frame_times_[index];
    const Pose2 pose = path_->at(t);
    const CameraOptions& o = renderer_->options();
    const size_t pixels = static_cast<size_t>(o.width) * o.height;
    // Reuse last frame's buffers when nobody holds them any more (the usual case: a run drops
    // samples no sensor takes): no fresh pages to fault in at every frame.
    if (!rgb_buf_ || rgb_buf_.use_count() > 1)
      rgb_buf_ = std::make_shared<std::vector<uint8_t>>(pixels * 3);
    if (!depth_buf_ || depth_buf_.use_count() > 1)
      depth_buf_ = std::make_shared<std::vector<uint8_t>>(pixels * 2);
    renderer_->render(pose, light_gain(*world_, {pose.x, pose.y}, t),
                      occluders_at(*world_, t, pose), index, rgb_buf_->data(),
                      reinterpret_cast<uint16_t*>(depth_buf_->data()));  // new[]: aligned
    RgbdFrame frame;
    frame.color.width = frame.depth.width = o.width;
    frame.color.height = frame.depth.height = o.height;
    frame.color.format = o.bgr ? PixelFormat::kBgr8 : PixelFormat::kRgb8;
    frame.depth.format = PixelFormat::kDepth16;
    frame.depth.depth_unit_m = 0.001;
    frame.color.data = rgb_buf_;
    frame.depth.data = depth_buf_;
    frame.intrinsics = renderer_->intrinsics();
    render_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return {t, rgbd_stream_, std::move(frame)};
  }

  std::mt19937_64 rng_;  // odometry, beacons and ranges: the 2-D simulator's draws
  std::string odom_stream_, range_stream_, gt_stream_, wifi_stream_, rgbd_stream_;
  double odom_rate_ = 50, range_rate_ = 2, gt_rate_ = 10, wifi_rate_ = 1, camera_rate_ = 15;
  bool range_on_ = true, wifi_on_ = false, camera_on_ = false;
  std::unique_ptr<World> world_;
  std::unique_ptr<PathModel> path_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<Exporter> exporter_;
  std::shared_ptr<std::vector<uint8_t>> rgb_buf_, depth_buf_;
  double end_t_ = 0;
  std::vector<std::pair<std::string, Eigen::Vector2d>> beacons_;
  std::vector<Sample> light_;       // everything but frames, in time order
  std::vector<double> gt_times_;
  std::vector<double> frame_times_;
  size_t next_light_ = 0, next_frame_ = 0;
  double path_length_m_ = 0, noise_sigma_db_ = 0, render_s_ = 0;
  size_t scans_ = 0, readings_ = 0;
};

}  // namespace wisp::sim

WISP_PLUGIN(wisp::sim::SimSource, wisp::PluginKind::kSource, "sim", "0.2.0",
            "Simulator: a robot in a floor plan with odometry, range beacons, WiFi APs, an "
            "RGB-D camera and ground truth")
