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
#include "sim_options.hpp"
#include "trajectory.hpp"
#include "wisp/error.hpp"
#include "wisp/source.hpp"
#include "world.hpp"

namespace wisp::sim {

class SimSource : public Source {
 public:
  static Schema schema() { return sim_schema(); }

  explicit SimSource(const Config& config) : SimSource(config, read_sim_options(config)) {}

  SimSource(const Config& config, const SimOptions& o) : rng_(config.seed()) {
    WaypointPath path = o.path;
    path.waypoints = read_points(config, "world.waypoints");
    if (path.waypoints.size() < 2)
      config.fail("world.waypoints", "expected at least 2 waypoints, found " +
                                         std::to_string(path.waypoints.size()));
    const std::string& prefix = o.stream_prefix;
    odom_stream_ = prefix + "odom";
    range_stream_ = prefix + "range";
    gt_stream_ = prefix + "groundtruth";
    survey_stream_ = prefix + "survey_pose";
    wifi_stream_ = prefix + "wifi";
    rgbd_stream_ = prefix + "rgbd";
    odom_rate_ = o.odometry_rate_hz;
    range_rate_ = o.range_rate_hz;
    gt_rate_ = o.groundtruth_rate_hz;
    wifi_rate_ = o.wifi_rate_hz;
    camera_rate_ = o.camera_rate_hz;
    range_on_ = o.range;
    wifi_on_ = o.wifi;
    camera_on_ = o.camera;

    const uint64_t seed = config.seed();
    world_ = std::make_unique<World>(
        o.world_file ? load_world_file(*o.world_file, derive_seed(seed, "world"))
                     : empty_world(derive_seed(seed, "world")));
    path_ = std::make_unique<PathModel>(path);
    end_t_ = path_->duration();
    if (o.max_duration_s > 0) end_t_ = std::min(end_t_, o.max_duration_s);
    if (o.survey_laps > o.laps)
      config.fail("groundtruth.survey_laps", "expected at most robot.laps (" +
                                                 std::to_string(o.laps) + "), found " +
                                                 std::to_string(o.survey_laps));
    if (o.survey_laps > 0) {
      WaypointPath survey = path;
      survey.laps = o.survey_laps;
      survey_end_t_ = PathModel(survey).duration();
    }

    place_beacons(config, o, path.waypoints);
    std::vector<Pose2> truth = sample_path(path, 1.0 / odom_rate_);
    const size_t ticks = static_cast<size_t>(std::floor(end_t_ * odom_rate_ + 1e-9)) + 1;
    if (truth.size() > ticks) truth.resize(ticks);
    simulate_odometry(o, truth);
    if (wifi_on_) simulate_wifi(o, seed);
    if (camera_on_) schedule_camera(config, o, seed);
    std::stable_sort(light_.begin(), light_.end(),
                     [](const Sample& a, const Sample& b) { return a.t < b.t; });

    if (o.export_dir) {
      std::vector<Eigen::Vector2d> beacons;
      for (const auto& b : beacons_) beacons.push_back(b.second);
      exporter_ =
          std::make_unique<Exporter>(o.exports, *world_, truth, beacons, frame_times_.size());
    }
  }

  std::vector<StreamInfo> streams() const override {
    std::vector<StreamInfo> out{{odom_stream_, payload_index_of<OdometrySample>(), odom_rate_}};
    if (range_on_) out.push_back({range_stream_, payload_index_of<RangeScan>(), range_rate_});
    out.push_back({gt_stream_, payload_index_of<GroundTruthSample>(), gt_rate_});
    if (survey_end_t_ > 0)
      out.push_back({survey_stream_, payload_index_of<GroundTruthSample>(), gt_rate_});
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
      if (!s)
        exporter_->finish();
      else if (s->stream != survey_stream_)  // groundtruth.txt has those poses already
        exporter_->write(*s);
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

  void place_beacons(const Config& config, const SimOptions& o,
                     const std::vector<Eigen::Vector2d>& waypoints) {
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
    const double margin = o.beacon_margin_m;
    lo.array() -= margin;
    hi.array() += margin;
    std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y());
    for (int i = 0; i < o.beacon_count; ++i) {
      const double x = ux(rng_);
      const double y = uy(rng_);
      beacons_.emplace_back("b" + std::to_string(i), Eigen::Vector2d(x, y));
    }
  }

  void simulate_odometry(const SimOptions& o, const std::vector<Pose2>& truth) {
    const double sigma_r = o.range_sigma_m;
    const double max_range = o.range_max_m;
    const double dropout = o.range_dropout;
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);

    const double dt = 1.0 / odom_rate_;
    OdometryModel odom(o.odometry, truth.front());  // the odometry frame starts at the true start
    long next_range = 0, next_gt = 0;
    for (size_t k = 0; k < truth.size(); ++k) {
      const double t = k * dt;
      if (k > 0) odom.step(truth[k - 1], truth[k], rng_);
      light_.push_back({t, odom_stream_, OdometrySample{Pose3::from_pose2(odom.pose())}});
      if (t + 1e-9 >= next_gt / gt_rate_) {
        light_.push_back({t, gt_stream_, GroundTruthSample{Pose3::from_pose2(truth[k])}});
        if (survey_end_t_ > 0 && t <= survey_end_t_ + 1e-9)
          light_.push_back({t, survey_stream_, GroundTruthSample{Pose3::from_pose2(truth[k])}});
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

  void simulate_wifi(const SimOptions& o, uint64_t seed) {
    noise_sigma_db_ = o.radio.noise_sigma_db;
    const double latency = o.wifi_latency_s;
    const double scan_drop = o.wifi_scan_drop;
    const RadioModel radio(*world_, o.radio, derive_seed(seed, "radio"));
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

  void schedule_camera(const Config& config, const SimOptions& o, uint64_t seed) {
    if (o.camera_options.height_m >= world_->wall_height_m)
      config.fail("camera.height_m", "expected below the wall height (" +
                                         std::to_string(world_->wall_height_m) + " m)");
    renderer_ = std::make_unique<Renderer>(*world_, o.camera_options, derive_seed(seed, "camera"));
    const bool gt_at_frames = o.groundtruth_at_frames;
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
  std::string odom_stream_, range_stream_, gt_stream_, survey_stream_, wifi_stream_, rgbd_stream_;
  // Set from the options in the constructor.
  double odom_rate_ = 0, range_rate_ = 0, gt_rate_ = 0, wifi_rate_ = 0, camera_rate_ = 0;
  bool range_on_ = false, wifi_on_ = false, camera_on_ = false;
  std::unique_ptr<World> world_;
  std::unique_ptr<PathModel> path_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<Exporter> exporter_;
  std::shared_ptr<std::vector<uint8_t>> rgb_buf_, depth_buf_;
  double end_t_ = 0;
  double survey_end_t_ = 0;  ///< when the survey laps end; 0: no survey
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
