// Wheel-odometry front end: turns successive odometry poses into relative-pose measurements
// with a covariance from a random-walk noise model (variances grow with distance and angle).
#include <cmath>
#include <optional>

#include "wisp/sensor.hpp"

namespace wisp {

class OdometrySensor : public Sensor {
 public:
  static Schema schema() {
    Schema s;
    s.add("noise_trans", ValueType::kDouble, "0.02", "m/sqrt(m)",
          "Distance error: standard deviation after 1 m driven (variance grows linearly).")
        .range(0, 10);
    s.add("noise_rot", ValueType::kDouble, "0.02", "rad/sqrt(rad)",
          "Heading error: standard deviation after turning 1 rad.")
        .range(0, 10);
    s.add("noise_rot_per_m", ValueType::kDouble, "0.005", "rad/sqrt(m)",
          "Heading error: standard deviation after 1 m driven.")
        .range(0, 10);
    s.add("min_sigma_m", ValueType::kDouble, "0.001", "m",
          "Floor of the translation standard deviation of one increment (keeps the "
          "covariance invertible when standing still).")
        .range(1e-9, 10);
    s.add("min_sigma_rad", ValueType::kDouble, "0.001", "rad",
          "Floor of the rotation standard deviation of one increment.")
        .range(1e-9, 10);
    s.add("every_n", ValueType::kInt, "1", "samples",
          "Emit one measurement every n odometry samples (the motion in between is composed).")
        .range(1, 100000);
    return s;
  }

  explicit OdometrySensor(const Config& c)
      : k_trans_(c.get_double("noise_trans")),
        k_rot_(c.get_double("noise_rot")),
        k_rot_m_(c.get_double("noise_rot_per_m")),
        min_m_(c.get_double("min_sigma_m")),
        min_rad_(c.get_double("min_sigma_rad")),
        every_n_(c.get_int("every_n")) {}

  bool accepts(const Sample& s) const override { return s.as<OdometrySample>() != nullptr; }

  void process(const Sample& s, const Estimator&, SensorOutput& out) override {
    const Pose3& pose = s.as<OdometrySample>()->pose;
    if (!anchor_) {
      anchor_ = {s.t, pose};
      return;
    }
    if (++pending_ < every_n_) return;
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
    const double var_t = k_trans_ * k_trans_ * ds + min_m_ * min_m_;
    const double var_r = k_rot_ * k_rot_ * dth + k_rot_m_ * k_rot_m_ * ds + min_rad_ * min_rad_;
    Vector6d diag;
    // Planar odometry: z, roll and pitch only get the floor, so an SE(3) backend stays flat.
    diag << var_t, var_t, min_m_ * min_m_, min_rad_ * min_rad_, min_rad_ * min_rad_, var_r;
    return diag.asDiagonal();
  }

  double k_trans_, k_rot_, k_rot_m_, min_m_, min_rad_;
  int64_t every_n_;
  std::optional<StampedPose> anchor_;
  int64_t pending_ = 0;
  size_t emitted_ = 0;
  double distance_m_ = 0;
};

}  // namespace wisp

WISP_PLUGIN(wisp::OdometrySensor, wisp::PluginKind::kSensor, "odometry", "0.1.0",
            "Wheel odometry poses -> relative-pose measurements with a random-walk covariance")
