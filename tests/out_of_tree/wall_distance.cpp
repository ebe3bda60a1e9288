// A third-party measurement type: the distance from the robot to a straight wall (a line
// y = wall_y_m, seen by a side-looking range sensor), a measurement core does not know. The
// sensor brings its own residual model; the graph, the EKF and the particle filter use it
// through wisp/pose_residual.hpp with no change to core. The readings are synthesised from the
// run's ground truth with seeded noise, as a simulator would.
#include <random>

#include <wisp/pose_residual.hpp>
#include <wisp/sensor.hpp>

namespace {

// r = ((y − wall) − measured) / σ: one whitened residual on one pose [t q].
struct WallDistanceResidual {
  double wall_y, measured, sigma;
  template <class T>
  bool operator()(const T* pose, T* r) const {
    r[0] = ((pose[1] - T(wall_y)) - T(measured)) / T(sigma);
    return true;
  }
};

class WallDistance : public wisp::Sensor {
 public:
  static wisp::Schema schema() {
    wisp::Schema s;
    s.add("wall_y_m", wisp::ValueType::kDouble, "0", "m", "The wall: the line y = wall_y_m.");
    s.add("sigma_m", wisp::ValueType::kDouble, "0.05", "m", "Noise of each distance.")
        .range(1e-6, 1e6);
    s.add("every", wisp::ValueType::kInt, "10", "samples",
          "One distance every this many ground-truth samples.")
        .range(1, 1e9);
    return s;
  }
  explicit WallDistance(const wisp::Config& c)
      : wall_y_(c.get_double("wall_y_m")),
        sigma_(c.get_double("sigma_m")),
        every_(c.get_int("every")),
        rng_(c.seed()) {}

  bool accepts(const wisp::Sample& s) const override {
    return s.as<wisp::GroundTruthSample>() != nullptr;
  }
  void process(const wisp::Sample& s, const wisp::Estimator&, wisp::SensorOutput& out) override {
    if (count_++ % every_ != 0) return;
    const double y = s.as<wisp::GroundTruthSample>()->pose.t.y();
    const double measured = (y - wall_y_) + sigma_ * noise_(rng_);
    wisp::ModelMeasurement m;
    m.times = {s.t};
    m.model = std::make_shared<wisp::AutoDiffPoseResidual<WallDistanceResidual, 1>>(
        "wall_distance", WallDistanceResidual{wall_y_, measured, sigma_});
    out.measurements.push_back(std::move(m));
    ++emitted_;
  }
  wisp::Metrics metrics() const override { return {{"distances", double(emitted_)}}; }

 private:
  double wall_y_, sigma_;
  int64_t every_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
  int64_t count_ = 0, emitted_ = 0;
};

}  // namespace

WISP_PLUGIN(WallDistance, wisp::PluginKind::kSensor, "wall_distance", "1.0.0",
            "Out-of-tree example: a measurement type of its own (distance to a wall)")
