#include "wisp/evaluators/loop_truth_score.hpp"

#include <algorithm>

namespace wisp {

std::optional<bool> LoopTruthScore::true_loop(const PlanarTruth& truth, double t_a, double t_b) const {
  const auto pa = truth.position_at(t_a), pb = truth.position_at(t_b);
  if (!pa || !pb) return std::nullopt;
  return (*pa - *pb).norm() <= true_radius_m_;
}

void LoopTruthScore::put_metrics(const PlanarTruth& truth, const std::string& prefix, Metrics& m) const {
  double counts[2][2] = {{0, 0}, {0, 0}};  // [accepted][true]
  for (const Decision& d : decisions_)
    if (const auto truly = true_loop(truth, d.t_a, d.t_b)) counts[d.accepted][*truly] += 1;
  m[prefix + "accepted_true"] = counts[1][1];
  m[prefix + "accepted_false"] = counts[1][0];
  m[prefix + "rejected_true"] = counts[0][1];
  m[prefix + "rejected_false"] = counts[0][0];
  // A negative bound: no scored loop of that kind.
  double true_max = -1, false_min = -1;
  for (const FingerprintDistance& f : fingerprint_distances_) {
    const auto truly = true_loop(truth, f.t_a, f.t_b);
    if (!truly) continue;
    if (*truly) true_max = std::max(true_max, f.db);
    else false_min = false_min < 0 ? f.db : std::min(false_min, f.db);
  }
  if (true_max >= 0) m[prefix + "fingerprint_db_true_max"] = true_max;
  if (false_min >= 0) m[prefix + "fingerprint_db_false_min"] = false_min;
}

}  // namespace wisp
