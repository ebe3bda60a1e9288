#include "loop_gate.hpp"

#include <Eigen/Cholesky>

#include "wisp/nearest_in_time.hpp"

namespace wisp::vision {

void LoopGate::add_fix(double t, const Eigen::Vector2d& p, const Eigen::Matrix2d& covariance) {
  if (o_.wifi_gate) fixes_.push_back({t, p, covariance});
}

void LoopGate::add_scan(double t, const WifiScan& scan) {
  if (o_.fingerprints) fingerprints_.emplace_back(t, fingerprint_of(scan));
}

const LoopGate::Fix* LoopGate::fix_near(double t) const {
  return nearest_in_time_within(fixes_, t, o_.max_dt_s, [](const Fix& f) { return f.t; },
                                TimeTie::kEarlier);
}

const Fingerprint* LoopGate::fingerprint_near(double t) const {
  const auto* f = nearest_in_time_within(
      fingerprints_, t, o_.max_dt_s,
      [](const std::pair<double, Fingerprint>& f) { return f.first; }, TimeTie::kEarlier);
  return f ? &f->second : nullptr;
}

LoopVerdict LoopGate::check(double t_a, double t_b, const Eigen::Vector2d& offset,
                            const Eigen::Matrix2d& offset_covariance) {
  LoopVerdict v;
  if (o_.wifi_gate) {
    const Fix* a = fix_near(t_a);
    const Fix* b = fix_near(t_b);
    if (!a || !b) {
      ++unchecked_;
    } else {
      const Eigen::Vector2d d = b->p - a->p - offset;
      const Eigen::Matrix2d S = a->covariance + b->covariance + offset_covariance;
      if (!(d.dot(S.ldlt().solve(d)) <= o_.wifi_chi2)) {
        ++rejected_wifi_;
        v.kind = LoopVerdict::Kind::kRejectedWifi;
        return v;
      }
    }
  }
  if (o_.fingerprints) {
    const Fingerprint* a = fingerprint_near(t_a);
    const Fingerprint* b = fingerprint_near(t_b);
    const double db =
        a && b ? fingerprint_distance_db(*a, *b, o_.fingerprint_top_k, o_.fingerprint_floor_dbm) : -1;
    if (db >= 0) v.fingerprint_db = db;
    if (db > o_.fingerprint_max_db) {
      ++rejected_fingerprint_;
      v.kind = LoopVerdict::Kind::kRejectedFingerprint;
    }
  }
  return v;
}

void LoopGate::put_metrics(Metrics& m) const {
  m["loop.rejected_wifi"] = static_cast<double>(rejected_wifi_);
  m["loop.unchecked_no_wifi"] = static_cast<double>(unchecked_);
  if (o_.fingerprints) m["loop.rejected_fingerprint"] = static_cast<double>(rejected_fingerprint_);
}

}  // namespace wisp::vision
