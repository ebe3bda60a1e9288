#pragma once
// How particles move between two observations: by the composed relative motion a sensor
// measured (odometry, PDR), sampled from its covariance, or, with no motion sensor, by Lim's
// model of a walker: a speed drawn around a mean, a heading change drawn from a mixture of
// ahead, left, right and (rarely) back.
#include <Eigen/Core>
#include <random>

#include "wisp/measurement.hpp"

namespace wisp::pf {

/// The relative motions since the last observation, composed, with the first-order
/// covariance of [x y θ] in the frame of the pose they start from.
class ComposedMotion {
 public:
  void add(const RelativePose& m);
  bool empty() const { return count_ == 0; }
  void clear() { *this = ComposedMotion(); }
  const Eigen::Vector3d& delta() const { return delta_; }
  /// Lower-triangular L with L Lᵀ = covariance (a small floor keeps it positive definite).
  Eigen::Matrix3d cholesky(double min_sigma_m, double min_sigma_rad) const;

 private:
  Eigen::Vector3d delta_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
  int count_ = 0;
};

struct HumanMotionOptions {
  double speed_mps = 1.0;        ///< mean walking speed
  double speed_sigma_mps = 0.4;  ///< its spread (clamped at 0)
  double step_s = 1.0;           ///< the model moves in sub-steps of at most this long
  double p_left = 0.06, p_right = 0.06, p_back = 0.02;  ///< the rest goes ahead
  double ahead_sigma_rad = 0.15;  ///< heading change of a step ahead
  double turn_sigma_rad = 0.3;    ///< spread about ±90° and 180°
  /// Direction of travel from RSS gradients (rss_gradient.hpp): each particle's turn is drawn
  /// given the trends of the last two scans under its own map.
  bool rss_gradient = false;
};

/// Evidence on a sub-step's turn: the log-likelihood of what was observed under each branch of
/// the heading mixture (rss_gradient.hpp). Each branch is then drawn in proportion to its
/// probability times exp of its entry; all equal (all zero) leaves the mixture as it is.
struct TurnEvidence {
  double ahead = 0, left = 0, right = 0, back = 0;
};

/// Moves (x, y, θ) by `composed` sampled with `L` (its Cholesky factor): pose ∘ (delta + L n).
void sample_relative(double& x, double& y, double& theta, const Eigen::Vector3d& delta,
                     const Eigen::Matrix3d& L, std::mt19937_64& rng);

/// Moves (x, y, θ) by the human model over one sub-step of `dt` seconds, its turn drawn given
/// `evidence` when there is some (the same draws either way, so a null `evidence` is the model
/// bit for bit).
void sample_human_step(double& x, double& y, double& theta, double dt,
                       const HumanMotionOptions& o, std::mt19937_64& rng,
                       const TurnEvidence* evidence = nullptr);

}  // namespace wisp::pf
