#pragma once
// The survey-free side of the filter (slam.enabled): the APs that are not on the known map,
// learned by every particle from its own path. A new AP waits until its readings trilaterate
// (core's initialise_landmark, as the graph and the EKF do), then starts spread by
// slam.init_sigma_m and is updated along the particle's path (ap_beliefs.hpp). The readings
// are placed either at the filter's mean positions (one start for all particles) or at each
// particle's own (each particle its own start). A range-only EKF started at the receiver
// would have no direction to learn from, hence the trilateration first.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ap_beliefs.hpp"
#include "particles.hpp"
#include "rank_likelihood.hpp"
#include "pf_options.hpp"
#include "wisp/estimate.hpp"
#include "wisp/landmark_init.hpp"

namespace wisp::pf {

class LearnedAps {
 public:
  /// `seed`: the run's, for the side a particle puts an AP heard from one line only on.
  LearnedAps(const PfOptions& options, uint64_t seed);

  /// Queues one reading of an AP not on the known map, for the scan being weighed.
  void queue(const std::string& ap_id, double rssi_dbm, double sigma_db);
  bool queued() const { return !queue_.empty(); }
  /// Serial part of a scan: readings of APs not started yet join their buffers (at
  /// `mean_of()`, the filter's mean position, asked for only then; none while the filter is
  /// not localised, and the reading is unplaced) and may start them. True when some
  /// queued readings are to be weighed (all of them when each particle places its own).
  template <typename MeanOf>
  bool prepare(const MeanOf& mean_of) {
    if (per_particle_) return !queue_.empty();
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
  /// With per-particle placement, a reading of an AP particle i has not started yet joins its
  /// own buffer at (x, y) and is weighed by the density of a reading of an AP that could be
  /// anywhere: uniform over the span of the readings seen so far (so that a particle gains
  /// nothing by having mapped less). Safe to call for different particles concurrently.
  /// `predicted`, when given, receives the map's prediction of each queued reading, in queue
  /// order (unmapped where particle i has no such AP), for a likelihood of the scan's order.
  double weigh(size_t i, double x, double y, std::vector<PredictedRss>* predicted = nullptr);
  /// The queued readings, dBm, in queue order (after prepare: those weigh() will weigh).
  std::vector<double> queued_rssi() const;
  /// The learned index of an AP queued at least once, if it was.
  std::optional<size_t> index_of(const std::string& ap_id) const;
  /// Where particle i's map puts learned AP `ap` (the shared start if it has none of its own
  /// and the readings are placed at the mean), or null when it has not mapped it.
  const Eigen::Vector3d* belief_mean(size_t i, size_t ap) const;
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
  /// A particle's own readings of an AP it has not started, newest first, shared between the
  /// particles that descend from it (immutable, as the beliefs are).
  struct OwnReadings {
    BufferedReading reading;
    std::shared_ptr<const OwnReadings> before;
    int count = 1;
  };
  struct ParticleState {
    ParticleMap beliefs;                                      ///< by learned AP index
    std::vector<std::shared_ptr<const OwnReadings>> waiting;  ///< per-particle placement
  };
  void wait(const Reading& r, const Eigen::Vector2d& at);
  /// Per-particle placement: adds the reading at (x, y) to the particle's own buffer of the
  /// AP and starts the AP when the buffer trilaterates.
  void wait_own(ParticleState& state, size_t particle, const Reading& r, double x, double y) const;
  /// Log-density of a reading of an AP no map has, relative to a perfect prediction.
  double unmapped_loglik(const Reading& r) const;
  std::shared_ptr<const ApBelief> start_at(const LandmarkInit& start, int readings) const;

  ApSlamOptions slam_;
  LandmarkInitOptions init_;
  /// Per-particle placement: trilateration from positions along one line is allowed, the
  /// particle then taking one of the two mirror images (init_.min_spread_m decides when).
  LandmarkInitOptions init_own_;
  uint64_t seed_ = 0;
  double rssi_min_dbm_ = INFINITY, rssi_max_dbm_ = -INFINITY;  ///< of every queued reading
  double eta_;
  std::map<std::string, size_t> index_;
  std::vector<std::string> ids_;
  std::vector<std::shared_ptr<const ApBelief>> starts_;  ///< by learned index; null: waiting
  std::vector<std::vector<BufferedReading>> waiting_;    ///< until it trilaterates
  std::vector<ParticleState> maps_;                      ///< by particle
  bool per_particle_ = false;                            ///< slam.placement: particle
  std::vector<Reading> queue_;
  size_t unplaced_ = 0;
};

}  // namespace wisp::pf
