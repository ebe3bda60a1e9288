// The simulator source: a robot driving laps of a waypoint loop in a 2-D world with range
// beacons. Yields noisy wheel odometry, noisy ranges to the beacons in reach, and ground truth.
// Every draw comes from the instance seed, so a config gives the same samples byte for byte.
#include <algorithm>
#include <cmath>
#include <random>

#include "trajectory.hpp"
#include "wisp/error.hpp"
#include "wisp/source.hpp"

namespace wisp::sim {
namespace {

struct Beacon {
  std::string id;
  Eigen::Vector2d position;
};

}  // namespace

class SimSource : public Source {
 public:
  static Schema schema() {
    Schema s;
    s.add("world.waypoints", ValueType::kList, "[[0, 0], [20, 0], [20, 10], [0, 10]]", "m",
          "Loop of [x, y] waypoints the robot visits in order, returning to the first.");
    s.add("robot.speed_mps", ValueType::kDouble, "0.5", "m/s", "Forward speed.").range(0.01, 20);
    s.add("robot.turn_rate_rps", ValueType::kDouble, "0.5", "rad/s", "Turn rate at waypoints.")
        .range(0.01, 20);
    s.add("robot.laps", ValueType::kInt, "2", "", "Laps of the loop.").range(1, 1000);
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
    s.add("beacons.count", ValueType::kInt, "6", "",
          "Number of beacons placed uniformly at random around the loop (ignored when "
          "beacons.positions is set).")
        .range(0, 10000);
    s.add("beacons.margin_m", ValueType::kDouble, "3", "m",
          "Random beacons lie in the loop's bounding box grown by this margin.")
        .range(0, 1000);
    s.add("beacons.positions", ValueType::kList, "[]", "m",
          "Explicit beacon positions as [x, y]; ids are b0, b1, ...");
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
    s.add("stream_prefix", ValueType::kString, "", "",
          "Prefix of the stream names (odom, range, groundtruth), to run two simulators.");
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
    odom_rate_ = config.get_double("odometry.rate_hz");
    range_rate_ = config.get_double("range.rate_hz");
    gt_rate_ = config.get_double("groundtruth.rate_hz");

    place_beacons(config, path.waypoints);
    simulate(config, sample_path(path, 1.0 / odom_rate_));
  }

  std::vector<StreamInfo> streams() const override {
    return {{odom_stream_, payload_index_of<OdometrySample>(), odom_rate_},
            {range_stream_, payload_index_of<RangeScan>(), range_rate_},
            {gt_stream_, payload_index_of<GroundTruthSample>(), gt_rate_}};
  }

  std::optional<Sample> next() override {
    if (next_ >= samples_.size()) return std::nullopt;
    return samples_[next_++];
  }

  std::optional<size_t> size_hint() const override { return samples_.size(); }

  std::vector<LandmarkEstimate> groundtruth_landmarks() const override {
    std::vector<LandmarkEstimate> out;
    for (const auto& b : beacons_) {
      LandmarkEstimate l;
      l.id = b.id;
      l.position = Eigen::Vector3d(b.position.x(), b.position.y(), 0.0);
      out.push_back(l);
    }
    return out;
  }

  Metrics metrics() const override {
    return {{"samples", static_cast<double>(samples_.size())},
            {"beacons", static_cast<double>(beacons_.size())},
            {"duration_s", samples_.empty() ? 0.0 : samples_.back().t},
            {"path_length_m", path_length_m_}};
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
    const auto explicit_positions = read_points(config, "beacons.positions");
    if (!explicit_positions.empty()) {
      for (size_t i = 0; i < explicit_positions.size(); ++i)
        beacons_.push_back({"b" + std::to_string(i), explicit_positions[i]});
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
      beacons_.push_back({"b" + std::to_string(i), {x, y}});
    }
  }

  void simulate(const Config& config, const std::vector<Pose2>& truth) {
    const double k_trans = config.get_double("odometry.noise_trans");
    const double k_rot = config.get_double("odometry.noise_rot");
    const double k_rot_m = config.get_double("odometry.noise_rot_per_m");
    const double sigma_r = config.get_double("range.sigma_m");
    const double max_range = config.get_double("range.max_range_m");
    const double dropout = config.get_double("range.dropout");
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);

    const double dt = 1.0 / odom_rate_;
    Pose2 odom = truth.front();  // the odometry frame starts at the true start pose
    long next_range = 0, next_gt = 0;
    for (size_t k = 0; k < truth.size(); ++k) {
      const double t = k * dt;
      if (k > 0) {
        // Corrupt the true increment and integrate it: odometry drifts like a wheel encoder.
        const Pose2 inc = truth[k - 1].between(truth[k]);
        const double ds = std::hypot(inc.x, inc.y);
        path_length_m_ += ds;
        // Random-walk errors: variances grow linearly with distance driven and angle turned.
        const double s_noise = k_trans * std::sqrt(ds);
        const double r_noise =
            std::sqrt(k_rot * k_rot * std::abs(inc.theta) + k_rot_m * k_rot_m * ds);
        const double scale = ds > 0 ? 1.0 + s_noise / ds * gauss(rng_) : 1.0;
        const Pose2 noisy(inc.x * scale, inc.y * scale, inc.theta + r_noise * gauss(rng_));
        odom = odom.compose(noisy);
      }
      samples_.push_back({t, odom_stream_, OdometrySample{Pose3::from_pose2(odom)}});
      if (t + 1e-9 >= next_gt / gt_rate_) {
        samples_.push_back({t, gt_stream_, GroundTruthSample{Pose3::from_pose2(truth[k])}});
        ++next_gt;
      }
      if (t + 1e-9 >= next_range / range_rate_) {
        RangeScan scan;
        const Eigen::Vector2d p(truth[k].x, truth[k].y);
        for (const auto& b : beacons_) {
          const double r = (b.position - p).norm();
          const double noise = gauss(rng_);
          const bool lost = uniform(rng_) < dropout;
          if (r > max_range || lost) continue;
          scan.readings.push_back({b.id, std::max(0.0, r + sigma_r * noise)});
        }
        samples_.push_back({t, range_stream_, std::move(scan)});
        ++next_range;
      }
    }
  }

  std::mt19937_64 rng_;
  std::string odom_stream_, range_stream_, gt_stream_;
  double odom_rate_ = 50, range_rate_ = 2, gt_rate_ = 10;
  std::vector<Beacon> beacons_;
  std::vector<Sample> samples_;
  size_t next_ = 0;
  double path_length_m_ = 0;
};

}  // namespace wisp::sim

WISP_PLUGIN(wisp::sim::SimSource, wisp::PluginKind::kSource, "sim", "0.1.0",
            "2-D simulator: a robot on a waypoint loop with odometry, range beacons, ground truth")
