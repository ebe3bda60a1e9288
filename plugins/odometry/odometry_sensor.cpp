// Wheel-odometry front end: turns successive odometry poses into relative-pose measurements
// with a covariance from a random-walk noise model (variances grow with distance and angle).
#include <cmath>
#include <optional>

#include "odometry_options.hpp"
#include "wisp/sensor.hpp"

namespace wisp {

class OdometrySensor : public Sensor {
 public:
  static Schema schema() { return odometry::odometry_schema(); }

  explicit OdometrySensor(const Config& c) : options_(odometry::read_odometry_options(c)) {}

  bool accepts(const Sample& s) const override { return s.as<OdometrySample>() != nullptr; }

  void process(const Sample& s, const Estimator&, SensorOutput& out) override {
    const Pose3& pose = s.as<OdometrySample>()->pose;
    if (!anchor_) {
      anchor_ = {s.t, pose};
      return;
    }
    if (++pending_ < options_.every_n) return;
    pending_ = 0;
    RelativePose m;
    m.t_from = anchor_->t;
    m.t_to = s.t;
    m.delta = anchor_->pose.between(pose);
    m.covariance = covariance(m.delta);
    out.measurements.push_back(m);
    distance_m_ += m.delta.t.norm();
    ++emitted_;
    anchor_ = {s.t, pose};
  }

  Metrics metrics() const override {
    return {{"measurements", static_cast<double>(emitted_)}, {"distance_m", distance_m_}};
  }

 private:
  Matrix6d covariance(const Pose3& delta) const {
    const double ds = delta.t.norm();
    const double dth = std::abs(delta.to_pose2().theta);
    const odometry::OdometryOptions& o = options_;
    const double min_m = o.min_sigma_m, min_rad = o.min_sigma_rad;
    const double var_t = o.noise_trans * o.noise_trans * ds + min_m * min_m;
    const double var_r = o.noise_rot * o.noise_rot * dth +
                         o.noise_rot_per_m * o.noise_rot_per_m * ds + min_rad * min_rad;
    Vector6d diag;
    // Planar odometry: z, roll and pitch only get the floor, so an SE(3) backend stays flat.
    diag << var_t, var_t, min_m * min_m, min_rad * min_rad, min_rad * min_rad, var_r;
    return diag.asDiagonal();
  }

  odometry::OdometryOptions options_;
  std::optional<StampedPose> anchor_;
  int64_t pending_ = 0;
  size_t emitted_ = 0;
  double distance_m_ = 0;
};

}  // namespace wisp

WISP_PLUGIN(wisp::OdometrySensor, wisp::PluginKind::kSensor, "odometry", "0.1.0",
            "Wheel odometry poses -> relative-pose measurements with a random-walk covariance")
