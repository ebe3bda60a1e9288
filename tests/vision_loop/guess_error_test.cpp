// vision_orb's estimate of how far the constant-velocity guess carries a lost stretch
// (plugins/vision_orb/guess_error.*), on simulated motion with known truth: a robot driving
// straight at constant speed, tracked with a pose noise that does not accumulate (tracking
// against a map), the guess the mean motion of the last 30 tracked frames as the tracker's.
// Its predicted variance over k lost frames against the guess's true error after k frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <random>

#include "guess_error.hpp"

namespace wisp::vision {
namespace {

Eigen::Isometry3d at(const Vector6d& x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = x.head<3>();
  if (x.tail<3>().norm() > 0)
    T.linear() = Eigen::AngleAxisd(x.tail<3>().norm(), x.tail<3>().normalized()).toRotationMatrix();
  return T;
}

// The mean motion of the poses, as Tracker::lost_guess (first order).
Eigen::Isometry3d mean_motion(const std::deque<Eigen::Isometry3d>& p) {
  const Eigen::Isometry3d span = p.front().inverse() * p.back();
  const double n = static_cast<double>(p.size() - 1);
  const Eigen::AngleAxisd aa(span.rotation());
  Eigen::Isometry3d v = Eigen::Isometry3d::Identity();
  v.linear() = Eigen::AngleAxisd(aa.angle() / n, aa.axis()).toRotationMatrix();
  v.translation() = span.translation() / n;
  return v;
}

struct Drive {
  double nees_along_mean = 0;  ///< of the guess's true error after k frames, k = 1..max_k
  double sigma_1_m = 0;        ///< predicted after one lost frame, along the axis
};

// `frames` tracked frames along the optical axis at 0.04 m a frame (0.6 m/s at 15 fps), each
// pose off the truth by N(0, pose_sigma) per translation axis and N(0, pose_sigma / 4 m) per
// rotation axis; then guesses carried k frames from every 50th frame, k up to max_k.
Drive drive(double pose_sigma, int frames, int max_k, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0, 1);
  std::vector<Eigen::Isometry3d> truth, tracked;
  for (int i = 0; i < frames + max_k; ++i) {
    Vector6d x = Vector6d::Zero(), noise;
    x(2) = 0.04 * i;
    for (int c = 0; c < 6; ++c) noise(c) = pose_sigma * (c < 3 ? 1.0 : 0.25) * n01(rng);
    truth.push_back(at(x));
    tracked.push_back(at(x) * at(noise));
  }
  GuessError e(30, 64);
  std::deque<Eigen::Isometry3d> recent;
  for (int i = 0; i < frames; ++i) {
    std::optional<Eigen::Isometry3d> guess;
    if (recent.size() >= 2) guess = mean_motion(recent);
    e.add_tracked(tracked[i], guess);
    recent.push_back(tracked[i]);
    while (recent.size() > 31) recent.pop_front();
  }
  EXPECT_TRUE(e.ready());
  const GuessGrowth g = e.growth(true);
  Drive d;
  d.sigma_1_m = std::sqrt(g.frame_variance(1)(2));
  // Lost after frame i: the guess from the 31 tracked poses up to it, carried k frames, against
  // the true motion from the tracked pose at i (what the estimator chains the stretch from).
  double sum = 0;
  int n = 0;
  for (int i = 40; i + max_k < frames + max_k && i < frames; i += 50) {
    std::deque<Eigen::Isometry3d> last(tracked.begin() + i - 30, tracked.begin() + i + 1);
    const Eigen::Isometry3d v = mean_motion(last);
    Eigen::Isometry3d carried = Eigen::Isometry3d::Identity();
    double predicted = 0;
    for (int k = 1; k <= max_k; ++k) {
      carried = carried * v;
      predicted += g.frame_variance(k)(2);
      const Eigen::Isometry3d true_motion = tracked[i].inverse() * truth[i + k];
      const double err = (carried.inverse() * true_motion).translation()(2);
      sum += err * err / predicted;
      ++n;
    }
  }
  d.nees_along_mean = sum / n;
  return d;
}

TEST(GuessError, ALostStretchsSpreadIsTheGuesssTrueError) {
  // 1 mm of tracking noise, lost stretches up to 500 frames (33 s, the dark challenge's):
  // beyond the 64 frames measured, the fit's growth carries the prediction.
  for (uint64_t seed : {1, 2, 3}) {
    const Drive d = drive(0.001, 3000, 500, seed);
    std::printf("seed %d: NEES along the axis %.2f (1 if right), sigma of one lost frame %.2f mm\n",
                static_cast<int>(seed), d.nees_along_mean, 1e3 * d.sigma_1_m);
    EXPECT_GT(d.nees_along_mean, 0.3) << "seed " << seed << ": the spread is overstated";
    EXPECT_LT(d.nees_along_mean, 2.0) << "seed " << seed << ": the spread is understated";
    // Far below a hand-set 0.03 m a frame, and no smaller than the noise it is made of.
    EXPECT_LT(d.sigma_1_m, 0.005);
    EXPECT_GT(d.sigma_1_m, 0.0005);
  }
}

TEST(GuessError, NoisierTrackingGivesAWiderGuess) {
  const Drive quiet = drive(0.0005, 2000, 200, 4), noisy = drive(0.004, 2000, 200, 4);
  EXPECT_GT(noisy.sigma_1_m, 4 * quiet.sigma_1_m);
  EXPECT_GT(noisy.nees_along_mean, 0.3);
  EXPECT_LT(noisy.nees_along_mean, 2.0);
}

TEST(GuessError, NoEstimateBeforeEnoughTrackedFrames) {
  GuessError e(30);
  for (int i = 0; i < 30; ++i) e.add_tracked(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  EXPECT_FALSE(e.ready());  // the first frame has no predecessor to carry the guess from
  EXPECT_EQ(e.growth(true).frame_variance(1), Vector6d::Zero());
  e.add_break();
  e.add_tracked(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  EXPECT_FALSE(e.ready());  // a lost frame in between: no guess carried across it
}

}  // namespace
}  // namespace wisp::vision
