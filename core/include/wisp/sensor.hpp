#pragma once
// Sensor plugins (front ends) turn samples into measurements for the estimator.
#include <string>
#include <vector>

#include "wisp/estimator.hpp"
#include "wisp/measurement.hpp"
#include "wisp/plugin.hpp"
#include "wisp/sample.hpp"

namespace wisp {

/// What a sensor produces for one sample.
struct SensorOutput {
  std::vector<Measurement> measurements;
  std::vector<HealthReport> health;
};

class Sensor : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::kSensor; }
  /// Whether this sensor wants a sample. The runtime first filters by the `inputs:` streams
  /// of the sensor's YAML section when it has one, then asks this.
  virtual bool accepts(const Sample& sample) const = 0;
  /// Processes one sample. `estimator` is the current state, read-only (e.g. the poses WiFi
  /// mapping uses). Appends measurements and health reports to `out`.
  virtual void process(const Sample& sample, const Estimator& estimator, SensorOutput& out) = 0;
  /// A measurement another sensor instance (`from`) produced, delivered right after that
  /// sensor's process() and before the run's fusion policy decides whether the estimator gets
  /// it: e.g. vision keeps the WiFi fix of each keyframe to gate its loop closures.
  virtual void observe(const std::string& /*from*/, const Measurement& /*m*/) {}
  /// Called after the estimator consumed the measurements of `sample` (all sensors' process(),
  /// the estimator's add() and update()), for every sensor whose process() saw the sample:
  /// the place to read the estimate *at* this sample, e.g. to publish it.
  virtual void after_update(const Sample& /*sample*/, const Estimator& /*estimator*/) {}
  /// Called once after the last sample, before the estimator's finish().
  virtual void finish(const Estimator& /*estimator*/, SensorOutput& /*out*/) {}
  /// The landmarks this front end maps on its own (wifi_rssi's AP map, say), in the frame of
  /// the poses it mapped from (the estimator's, or a survey's); read once after finish(). The run writes them to
  /// landmarks_<instance>.csv and scores them as it scores the estimator's.
  virtual std::vector<LandmarkEstimate> mapped_landmarks() const { return {}; }
  /// A few words on the sensor's state for the progress line ("tracking, 3 loops", "41
  /// fixes"); empty says nothing. Called from the run's thread between samples, at most about
  /// ten times a second.
  virtual std::string status() const { return {}; }
};

}  // namespace wisp
