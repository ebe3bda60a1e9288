// A third-party sensor reading a sample type core does not know (wheel_ticks_source's
// counts): each pair of consecutive counts becomes the arc the robot drove between them, a
// RelativePose, as wheel odometry does.
#include <cmath>
#include <optional>

#include <wisp/sensor.hpp>

#include "wheel_ticks.hpp"

namespace {

class WheelTicksOdometry : public wisp::Sensor {
 public:
  static wisp::Schema schema() {
    wisp::Schema s;
    s.add("ticks_per_m", wisp::ValueType::kDouble, "100000", "1/m", "Encoder counts a metre.")
        .range(1, 1e9);
    s.add("wheel_base_m", wisp::ValueType::kDouble, "0.4", "m", "Distance between the wheels.")
        .range(0.01, 100);
    s.add("sigma_m", wisp::ValueType::kDouble, "0.01", "m", "Position noise of each step.")
        .range(1e-9, 1e3);
    return s;
  }
  explicit WheelTicksOdometry(const wisp::Config& c)
      : per_m_(c.get_double("ticks_per_m")),
        base_m_(c.get_double("wheel_base_m")),
        sigma_(c.get_double("sigma_m")) {}

  bool accepts(const wisp::Sample& s) const override {
    return wisp::plugin_payload<wheel_ticks::Ticks>(s, wheel_ticks::kPayloadType) != nullptr;
  }
  void process(const wisp::Sample& s, const wisp::Estimator&, wisp::SensorOutput& out) override {
    const auto* now = wisp::plugin_payload<wheel_ticks::Ticks>(s, wheel_ticks::kPayloadType);
    if (last_) {
      const double dl = (now->left - last_->left) / per_m_, dr = (now->right - last_->right) / per_m_;
      const double ds = 0.5 * (dl + dr), dtheta = (dr - dl) / base_m_;
      // The chord of the arc: exact for a constant turn rate between the two counts.
      const double chord = std::abs(dtheta) < 1e-12 ? ds : 2 * ds / dtheta * std::sin(dtheta / 2);
      wisp::RelativePose m;
      m.t_from = last_t_;
      m.t_to = s.t;
      m.delta.t = Eigen::Vector3d(chord * std::cos(dtheta / 2), chord * std::sin(dtheta / 2), 0);
      m.delta.q = Eigen::Quaterniond(Eigen::AngleAxisd(dtheta, Eigen::Vector3d::UnitZ()));
      m.covariance = wisp::Matrix6d::Identity() * (sigma_ * sigma_);
      out.measurements.push_back(m);
      ++steps_;
    }
    last_ = *now;
    last_t_ = s.t;
  }
  wisp::Metrics metrics() const override { return {{"steps", double(steps_)}}; }

 private:
  double per_m_, base_m_, sigma_;
  std::optional<wheel_ticks::Ticks> last_;
  double last_t_ = 0;
  int64_t steps_ = 0;
};

}  // namespace

WISP_PLUGIN(WheelTicksOdometry, wisp::PluginKind::kSensor, "wheel_ticks_odometry", "1.0.0",
            "Out-of-tree example: reads a sample type of its own (wheel encoder counts)")
