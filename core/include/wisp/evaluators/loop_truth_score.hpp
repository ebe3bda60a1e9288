#pragma once
// Loop closures a front end verified, scored against the truth: whether each accepted or
// rejected loop truly joins one place, and how far apart the radio fingerprints of true and
// false loops are (a fingerprint gate's margin).
#include <optional>
#include <string>
#include <vector>

#include "wisp/evaluators/planar_truth.hpp"
#include "wisp/plugin.hpp"

namespace wisp {

class LoopTruthScore {
 public:
  /// Two places are one when their true positions are at most true_radius_m apart.
  explicit LoopTruthScore(double true_radius_m) : true_radius_m_(true_radius_m) {}

  /// A verified loop between the keyframes at t_a and t_b, sent on or rejected.
  void add_decision(double t_a, double t_b, bool accepted) { decisions_.push_back({t_a, t_b, accepted}); }
  /// The fingerprint distance (dB) between the scans near t_a and t_b of a verified loop.
  void add_fingerprint_distance(double t_a, double t_b, double db) {
    fingerprint_distances_.push_back({t_a, t_b, db});
  }

  /// Whether the keyframes at t_a and t_b truly are one place; none without truth near both.
  std::optional<bool> true_loop(const PlanarTruth& truth, double t_a, double t_b) const;

  /// <prefix>accepted_true, accepted_false, rejected_true, rejected_false, and when there are
  /// scored fingerprint distances fingerprint_db_true_max, fingerprint_db_false_min.
  void put_metrics(const PlanarTruth& truth, const std::string& prefix, Metrics& m) const;

 private:
  struct Decision {
    double t_a, t_b;
    bool accepted;
  };
  struct FingerprintDistance {
    double t_a, t_b, db;
  };
  double true_radius_m_;
  std::vector<Decision> decisions_;
  std::vector<FingerprintDistance> fingerprint_distances_;
};

}  // namespace wisp
