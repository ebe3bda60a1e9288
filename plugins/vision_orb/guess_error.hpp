#pragma once
// How far a lost frame's constant-velocity guess is off, estimated from the frames that were
// tracked, instead of a hand-set sigma and growth law. At each tracked frame i the guess g_i
// a lost frame would have had (the mean motion of the tracked frames before it) is carried h
// frames ahead and compared with where tracking put frame i + h; over all i, per axis of
// [t, rotation vector] (right perturbation), the robust spread of that error is V(h), for
// h = 1, 2, 4, ... up to max_horizon. V(h) = c + a h + b h² is fitted to it (non-negative
// terms): c is the tracking's own noise, a a velocity that wanders, b a velocity that was off
// from the start and stays off (a robot driving straight at constant speed). The k-th lost
// frame in a row then gets the increment V(k) - V(k-1), so a stretch of k lost frames sums
// to V(k) (c + a + b for the first).
//
// Two spreads: the robust one (the median squared error over χ²(1)'s median) is the guess's
// error while the robot keeps its motion (the windows where it starts or stops a turn do not
// set it); the mean one (the mean squared error) is its error on average, those windows
// included. A lost frame whose motion nothing confirms (no depth fallback, or one that saw
// the motion change) needs the mean one: a robot that starts to move while the guess says it
// is at rest is off by a whole step a frame.
#include <cstddef>
#include <optional>
#include <vector>

#include "wisp/geometry.hpp"

namespace wisp::vision {

struct GuessGrowth {
  Vector6d c = Vector6d::Zero(), a = Vector6d::Zero(), b = Vector6d::Zero();
  /// The variance of the k-th lost frame in a row (k >= 1), per axis.
  Vector6d frame_variance(int k) const {
    const double kk = k < 1 ? 1 : k;
    return a + b * (2 * kk - 1) + (kk <= 1 ? c : Vector6d::Zero());
  }
};

class GuessError {
 public:
  explicit GuessError(size_t min_samples = 30, int max_horizon = 64)
      : min_samples_(min_samples), max_horizon_(max_horizon) {}

  /// A tracked frame: its camera pose and the guess it would have had if lost (none: it
  /// starts a run of tracked frames without one).
  void add_tracked(const Eigen::Isometry3d& T_wc, const std::optional<Eigen::Isometry3d>& guess);
  /// A frame that was not tracked: the run of tracked frames ends.
  void add_break();

  /// Enough tracked frames with a guess one frame ahead.
  bool ready() const { return guesses_ >= min_samples_; }
  size_t samples() const { return guesses_; }
  /// V(h) per axis at h = 1, 2, 4, ..., max_horizon (those with min_samples): the robust
  /// spread or the mean squared error.
  std::vector<std::pair<int, Vector6d>> spread(bool robust) const;
  /// The fitted growth of either; zero before ready().
  GuessGrowth growth(bool robust) const;

 private:
  struct Entry {
    Eigen::Isometry3d T_wc;
    std::optional<Eigen::Isometry3d> guess;
    size_t run;  ///< frames of one run of tracked frames share it
  };
  size_t min_samples_;
  int max_horizon_;
  size_t guesses_ = 0, run_ = 0;
  bool broken_ = true;
  std::vector<Entry> frames_;
};

}  // namespace wisp::vision
