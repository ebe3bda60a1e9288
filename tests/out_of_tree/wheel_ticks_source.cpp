// A third-party source with a sample type of its own: a differential-drive robot driving a
// circle, its encoders counted exactly (no noise), with the ground-truth pose beside each
// count so the run's ATE scores whatever a sensor makes of the counts.
#include <cmath>

#include <wisp/source.hpp>

#include "wheel_ticks.hpp"

namespace {

class WheelTicksSource : public wisp::PrecomputedSource {
 public:
  static wisp::Schema schema() {
    wisp::Schema s;
    s.add("radius_m", wisp::ValueType::kDouble, "5", "m", "Radius of the circle driven (left turn).")
        .range(0.1, 1e4);
    s.add("speed_mps", wisp::ValueType::kDouble, "1", "m/s", "Speed of the robot's centre.")
        .range(0.01, 100);
    s.add("rate_hz", wisp::ValueType::kDouble, "20", "Hz", "Encoder readings a second.")
        .range(1, 1e4);
    s.add("laps", wisp::ValueType::kDouble, "1", "", "Laps of the circle.").range(0.01, 100);
    s.add("ticks_per_m", wisp::ValueType::kDouble, "100000", "1/m", "Encoder counts a metre.")
        .range(1, 1e9);
    s.add("wheel_base_m", wisp::ValueType::kDouble, "0.4", "m", "Distance between the wheels.")
        .range(0.01, 100);
    return s;
  }
  explicit WheelTicksSource(const wisp::Config& c) {
    const double r = c.get_double("radius_m"), v = c.get_double("speed_mps");
    const double b = c.get_double("wheel_base_m"), per_m = c.get_double("ticks_per_m");
    const double duration = c.get_double("laps") * 2 * M_PI * r / v, dt = 1.0 / c.get_double("rate_hz");
    for (int k = 0; k * dt <= duration + 1e-9; ++k) {
      const double t = k * dt, s = v * t, theta = s / r;
      wheel_ticks::Ticks ticks;
      ticks.left = std::llround(s * (1 - b / (2 * r)) * per_m);
      ticks.right = std::llround(s * (1 + b / (2 * r)) * per_m);
      samples_.push_back({t, "ticks", wisp::make_plugin_payload(wheel_ticks::kPayloadType, ticks)});
      wisp::GroundTruthSample gt;
      gt.pose.t = Eigen::Vector3d(r * std::sin(theta), r * (1 - std::cos(theta)), 0);
      gt.pose.q = Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
      samples_.push_back({t, "groundtruth", gt});
    }
  }
  std::vector<wisp::StreamInfo> streams() const override {
    return {{"ticks", wisp::payload_index_of<wisp::PluginPayload>(), 0},
            {"groundtruth", wisp::payload_index_of<wisp::GroundTruthSample>(), 0}};
  }
};

}  // namespace

WISP_PLUGIN(WheelTicksSource, wisp::PluginKind::kSource, "wheel_ticks_source", "1.0.0",
            "Out-of-tree example: a sample type of its own (wheel encoder counts)")
