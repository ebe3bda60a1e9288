#pragma once
// Which sensor measurements reach the estimator. `all` (the default) passes everything: the
// estimator weighs them (loosely coupled with PoseFix, tightly coupled with raw Rssi). The
// paper's `degeneracy` mode switches instead: the fallback sensors' pose fixes pass only while
// the primary sensor is degenerate (its smallest eigenvalue of JᵀJ below a threshold, or no
// recent health report from it), so good vision is never pulled by metre-level WiFi fixes.
// `tight` keeps the fallback sensors' pose fixes from the estimator and lets their raw
// measurements (Rssi) through, so one graph weighs every reading against vision.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "wisp/config.hpp"
#include "wisp/measurement.hpp"
#include "wisp/plugin.hpp"

namespace wisp {

/// The run's `fusion:` keys (fusion_policy.cpp binds them).
struct FusionOptions {
  std::string mode = "all";  ///< all, degeneracy or tight
  std::optional<std::string> primary;
  std::vector<std::string> fallback;
  double threshold = 1000;
  double max_age_s = 0.5;
  double fix_information_scale = 1;
};

class FusionPolicy {
 public:
  static void add_schema(Schema& s);
  /// Reads the `fusion:` keys; names not among `sensors` become errors of the run.
  FusionPolicy(const Config& run, const std::set<std::string>& sensors, std::vector<std::string>& errors);

  /// The health reports `instance` produced for the current sample.
  void on_health(const std::string& instance, const std::vector<HealthReport>& reports);
  /// Whether a measurement of `instance` goes to the estimator; a fallback PoseFix that
  /// does is scaled by fusion.fix_information_scale.
  bool pass(const std::string& instance, Measurement& m);
  Metrics metrics() const;
  bool active() const { return degeneracy_ || tight_; }
  /// In `degeneracy` mode: the primary sensor and the eigenvalue threshold it is gated by.
  bool gates_on_degeneracy() const { return degeneracy_; }
  const std::string& primary() const { return primary_; }
  double threshold() const { return threshold_; }

 private:
  bool degeneracy_ = false, tight_ = false;
  std::string primary_;
  std::set<std::string> fallback_;
  double threshold_ = 0, max_age_s_ = 0, fix_scale_ = 1;
  double last_t_ = -1e300, last_value_ = 0;
  size_t passed_ = 0, suppressed_ = 0;
};

}  // namespace wisp
