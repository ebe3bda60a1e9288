// Range front end: range scans to identified beacons become range measurements, with
// readings outside the trusted interval dropped.
#include <cmath>

#include "wisp/sensor.hpp"

namespace wisp {

class RangingSensor : public Sensor {
 public:
  static Schema schema() {
    Schema s;
    s.add("sigma_m", ValueType::kDouble, "0.1", "m", "Standard deviation of one range.")
        .range(1e-6, 1e3);
    s.add("min_range_m", ValueType::kDouble, "0", "m", "Shorter readings are dropped.")
        .range(0, 1e6);
    s.add("max_range_m", ValueType::kDouble, "1e9", "m", "Longer readings are dropped.")
        .range(0, 1e12);
    return s;
  }

  explicit RangingSensor(const Config& c)
      : sigma_(c.get_double("sigma_m")),
        min_(c.get_double("min_range_m")),
        max_(c.get_double("max_range_m")) {
    if (min_ > max_) c.fail("min_range_m", "expected min_range_m <= max_range_m");
  }

  bool accepts(const Sample& s) const override { return s.as<RangeScan>() != nullptr; }

  void process(const Sample& s, const Estimator&, SensorOutput& out) override {
    for (const auto& r : s.as<RangeScan>()->readings) {
      if (!std::isfinite(r.range_m) || r.range_m < min_ || r.range_m > max_) {
        ++dropped_;
        continue;
      }
      out.measurements.push_back(Range{s.t, r.target_id, r.range_m, sigma_});
      ++emitted_;
    }
  }

  Metrics metrics() const override {
    return {{"ranges", static_cast<double>(emitted_)}, {"dropped", static_cast<double>(dropped_)}};
  }

 private:
  double sigma_, min_, max_;
  size_t emitted_ = 0, dropped_ = 0;
};

}  // namespace wisp

WISP_PLUGIN(wisp::RangingSensor, wisp::PluginKind::kSensor, "ranging", "0.1.0",
            "Range scans to beacons -> range measurements")
