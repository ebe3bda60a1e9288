#pragma once
// WiFi mapping, the paper's Algorithm 1: readings from known poses accumulate per AP; an AP
// seen often enough becomes a landmark, initialised at the mean of the poses it was heard
// from and refined (position, P(d0), η) by Levenberg-Marquardt with the poses held fixed.
// Only APs that received readings since the last update are re-solved, from their previous
// estimate.
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model.hpp"

namespace wisp::wifi {

/// One mapped AP.
struct ApEstimate {
  std::string id;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double p0_dbm = -40;
  double eta = 2;
  double sigma_db = 0;  ///< RMS of its readings' residuals (dB) at the solution
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< of the position, m²
  int observations = 0;
};

struct ApMapperOptions {
  RssiModelOptions model;
  int min_observations = 3;         ///< α: readings before an AP becomes a candidate
  bool rssi_weighted_init = false;  ///< weight the initial mean by received power (mW)
  double p0_prior_dbm = -40, p0_prior_sigma_db = 10;  ///< P(d0) prior
  double eta_prior = 2.0, eta_prior_sigma = 0.5;      ///< the global η each AP is pulled to
  /// Pulls the AP toward its initial mean: keeps APs heard only along a line finite.
  double position_prior_sigma_m = 30;
  int max_iterations = 25;
  /// An AP already solved is re-solved once its readings grew by this fraction since that
  /// solve: each solve costs all its readings, so re-solving on every reading would make
  /// mapping quadratic in the readings of an AP. 0 re-solves on every new reading.
  double resolve_growth = 0.1;
};

class ApMapper {
 public:
  explicit ApMapper(ApMapperOptions options) : options_(std::move(options)) {}

  /// One reading of `ap` taken at (x, y). `fresh` = false for readings restored from a saved
  /// map: they do not by themselves make the AP be re-solved.
  void add(const std::string& ap, const Eigen::Vector2d& pose, double rssi_dbm,
           bool fresh = true);
  /// As add, remembering the time of the pose so that reanchor can move the reading.
  void add_at(double t, const std::string& ap, const Eigen::Vector2d& pose, double rssi_dbm);
  /// Where the pose source now puts each reading added with add_at: an estimator revises
  /// past poses (a loop closure moves a stretch it had placed metres off), and a map kept
  /// at the poses of the time keeps their error in every later fix. APs whose readings
  /// moved are marked for solving; returns how many readings moved.
  size_t reanchor(const std::function<std::optional<Eigen::Vector2d>(double)>& pose_at);
  /// Marks for solving every candidate that has no estimate yet (after a restore).
  void mark_unsolved();
  /// Re-solves the candidate APs with enough new readings (all with new readings when
  /// `force`); returns how many were solved.
  size_t update(bool force = false);
  /// Changes the measurement model (e.g. the floor plan's wall loss) and marks every AP with
  /// readings for solving again: the next update(true) maps as if from the start.
  void set_model(const RssiModelOptions& model);
  /// Adds a previously mapped AP (e.g. loaded from aps.csv). If readings of it arrive later,
  /// its estimate is the warm start of the re-solve.
  void restore(const ApEstimate& ap);

  /// Mapped APs, by id.
  const std::map<std::string, ApEstimate>& aps() const { return aps_; }
  /// APs heard (candidates or not).
  size_t heard() const { return tracks_.size(); }
  size_t readings() const { return readings_; }

  /// One reading, where it was taken.
  struct Reading {
    double x, y, rssi_dbm;
    double t = std::numeric_limits<double>::quiet_NaN();  ///< the pose's time (add_at), or NaN
  };
  /// The readings of `ap` (empty for an AP never heard), e.g. for a GP over their residuals.
  const std::vector<Reading>& readings_of(const std::string& ap) const;

 private:
  struct Track {
    std::vector<Reading> readings;
    bool dirty = false;
    size_t solved_with = 0;  ///< readings at its last solve
  };
  void solve(const std::string& id, const Track& track);
  void append(const std::string& ap, const Reading& r, bool fresh);

  ApMapperOptions options_;
  std::map<std::string, Track> tracks_;
  std::map<std::string, ApEstimate> aps_;
  size_t readings_ = 0;
};

}  // namespace wisp::wifi
