#pragma once
// The survey-free side of the filter (slam.enabled): the APs that are not on the known map,
// learned by every particle from its own path. A new AP waits until its readings, placed at
// the filter's mean positions, trilaterate (core's initialise_landmark, as the graph and the
// EKF do); then each particle starts from that position, spread by slam.init_sigma_m, and
// updates it along its own path (ap_beliefs.hpp). A range-only EKF started at the receiver
// would have no direction to learn from.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ap_beliefs.hpp"
#include "particles.hpp"
#include "pf_options.hpp"
#include "wisp/estimate.hpp"
#include "wisp/landmark_init.hpp"

namespace wisp::pf {

class LearnedAps {
 public:
  explicit LearnedAps(const PfOptions& options);

  /// Queues one reading of an AP not on the known map, for the scan being weighed.
  void queue(const std::string& ap_id, double rssi_dbm, double sigma_db);
  bool queued() const { return !queue_.empty(); }
  /// Serial part of a scan: readings of APs not started yet join their buffers (at
  /// `mean_of()`, the filter's mean position, asked for only then; none while the filter is
  /// not localised, and the reading is unplaced) and may start them. True when some
  /// queued readings are of started APs, to be weighed.
  template <typename MeanOf>
  bool prepare(const MeanOf& mean_of) {
    bool asked = false;
    std::optional<Eigen::Vector2d> mean;
    std::vector<Reading> ready;
    for (const Reading& r : queue_) {
      if (starts_[r.ap]) {
        ready.push_back(r);
        continue;
      }
      if (!asked) mean = mean_of(), asked = true;
      if (mean)
        wait(r, *mean);
      else
        ++unplaced_;
    }
    queue_ = std::move(ready);
    return !queue_.empty();
  }
  /// The log-likelihood of the queued readings under particle i's map (updating the map).
  /// Safe to call for different particles concurrently.
  double weigh(size_t i, double x, double y);
  /// Ends a scan.
  void clear_queue() { queue_.clear(); }
  /// Sizes the per-particle maps to `n` particles (before a scan is weighed).
  void resize(size_t n) { maps_.resize(n); }
  /// After resampling: particle m inherits the map of particle idx[m].
  void resampled(const std::vector<size_t>& idx);
  /// Forgets every particle's map (the filter started again from nothing).
  void clear_maps() { maps_.clear(); }
  bool empty() const { return maps_.empty(); }
  size_t count() const { return ids_.size(); }
  /// Readings of APs not started yet that came while the filter was not localised (unused).
  size_t unplaced() const { return unplaced_; }
  /// The APs particle i has learned.
  std::vector<LandmarkEstimate> of_particle(size_t i) const;

 private:
  struct Reading {
    size_t ap;
    double rssi_dbm, sigma_db;
  };
  void wait(const Reading& r, const Eigen::Vector2d& at);

  ApSlamOptions slam_;
  LandmarkInitOptions init_;
  double eta_;
  std::map<std::string, size_t> index_;
  std::vector<std::string> ids_;
  std::vector<std::shared_ptr<const ApBelief>> starts_;  ///< by learned index; null: waiting
  std::vector<std::vector<BufferedReading>> waiting_;    ///< until it trilaterates
  std::vector<ParticleMap> maps_;                        ///< by particle
  std::vector<Reading> queue_;
  size_t unplaced_ = 0;
};

}  // namespace wisp::pf
