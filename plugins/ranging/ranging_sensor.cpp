// Range front end: range scans to identified beacons become range measurements, with
// readings outside the trusted interval dropped.
#include <cmath>

#include "ranging_options.hpp"
#include "wisp/sensor.hpp"

namespace wisp {

class RangingSensor : public Sensor {
 public:
  static Schema schema() { return ranging::ranging_schema(); }

  explicit RangingSensor(const Config& c) : options_(ranging::read_ranging_options(c)) {
    if (options_.min_range_m > options_.max_range_m)
      c.fail("min_range_m", "expected min_range_m <= max_range_m");
  }

  bool accepts(const Sample& s) const override { return s.as<RangeScan>() != nullptr; }

  void process(const Sample& s, const Estimator&, SensorOutput& out) override {
    for (const auto& r : s.as<RangeScan>()->readings) {
      if (!std::isfinite(r.range_m) || r.range_m < options_.min_range_m ||
          r.range_m > options_.max_range_m) {
        ++dropped_;
        continue;
      }
      out.measurements.push_back(Range{s.t, r.target_id, r.range_m, options_.sigma_m});
      ++emitted_;
    }
  }

  Metrics metrics() const override {
    return {{"ranges", static_cast<double>(emitted_)}, {"dropped", static_cast<double>(dropped_)}};
  }

 private:
  ranging::RangingOptions options_;
  size_t emitted_ = 0, dropped_ = 0;
};

}  // namespace wisp

WISP_PLUGIN(wisp::RangingSensor, wisp::PluginKind::kSensor, "ranging", "0.1.0",
            "Range scans to beacons -> range measurements")
