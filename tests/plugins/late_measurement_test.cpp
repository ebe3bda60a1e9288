// A WiFi fix (the pose fix wifi_rssi makes of a scan) that reaches the estimator 2 s late,
// after the odometry around it, is used and counted, not dropped, by the graph, the EKF and
// the particle filter: the final estimate moves as much as with the fix on time.
//
// The robot drives +x at 1 m/s for 10 s; its odometry (10 Hz) reads 10 % long, so dead
// reckoning ends 1 m ahead. One position fix at t = 5 s (x = 5 m, sigma 0.2 m) pulls it back.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "datasets_support.hpp"
#include "wisp/estimator.hpp"

namespace wisp::test {
namespace {

RelativePose odometry(int k) {
  RelativePose m;
  m.t_from = 0.1 * k;
  m.t_to = 0.1 * (k + 1);
  m.delta = Pose3::from_pose2(Pose2(0.11, 0, 0));  // truth: 0.1 m a step
  m.covariance.setIdentity();
  m.covariance *= 0.03 * 0.03;
  m.covariance(5, 5) = 0.002 * 0.002;
  return m;
}

PoseFix wifi_fix() {
  PoseFix f;
  f.t = 5.0;
  f.pose.t = Eigen::Vector3d(5.0, 0, 0);
  f.information(0, 0) = f.information(1, 1) = 1.0 / (0.2 * 0.2);  // position only
  return f;
}

enum class Fix { kNone, kOnTime, kLate };

struct Result {
  double x_end = 0;
  double late = 0;
};

/// Odometry step by step (each followed by update(), as the runtime does); the fix on time
/// (right after the odometry reaching 5 s) or 2 s late (after the odometry reaching 7 s).
Result drive(Estimator& est, Fix fix) {
  for (int k = 0; k < 100; ++k) {
    est.add(odometry(k));
    est.update();
    const double t = 0.1 * (k + 1);
    if ((fix == Fix::kOnTime && std::abs(t - 5.0) < 1e-9) ||
        (fix == Fix::kLate && std::abs(t - 7.0) < 1e-9)) {
      est.add(wifi_fix());
      est.update();
    }
  }
  // A fix that says nothing (sigma 1 km) at the end, so that every filter reports its pose at
  // 10 s (the particle filter moves its particles only at an observation).
  PoseFix last = wifi_fix();
  last.t = 10.0;
  last.pose.t.x() = 10.0;
  last.information(0, 0) = last.information(1, 1) = 1e-6;
  est.add(last);
  est.update();
  est.finish();
  Result r;
  r.x_end = est.latest_pose()->pose.t.x();
  const Metrics m = est.metrics();
  r.late = m.at("late_measurements");
  return r;
}

struct Case {
  const char* plugin;
  const char* yaml;
  double agree_m;  // late vs on time, final x
};

const Case kCases[] = {
    // A node every odometry step: the late fix gets the node of its own time.
    {"graph", "pose: se2\nkeyframe: {max_interval_s: 0.05}\n", 0.002},
    // Default keyframes (every 0.25 m: 0.3 s here): it gets the keyframe node nearest its
    // time, up to 0.15 s away, whose odometry differs from that of 5 s by up to 0.17 m.
    {"graph", "pose: se2\n", 0.08},
    {"ekf", "", 0.05},
    {"pf", "particles: 4000\ninit: origin\ninit_sigma_xy_m: 0.01\nloss: {kind: none}\n", 0.1},
};

TEST(LateMeasurement, AWifiFixTwoSecondsLateIsUsedAndCountedByEveryEstimator) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.plugin);
    auto none = make_plugin<Estimator>(c.plugin, PluginKind::kEstimator, c.yaml, "estimator", 1);
    auto on_time = make_plugin<Estimator>(c.plugin, PluginKind::kEstimator, c.yaml, "estimator", 1);
    auto late = make_plugin<Estimator>(c.plugin, PluginKind::kEstimator, c.yaml, "estimator", 1);
    const Result r0 = drive(*none, Fix::kNone);
    const Result r1 = drive(*on_time, Fix::kOnTime);
    const Result r2 = drive(*late, Fix::kLate);
    std::printf("%-6s final x: no fix %.3f, on time %.3f, 2 s late %.3f (truth 10)\n", c.plugin,
                r0.x_end, r1.x_end, r2.x_end);
    EXPECT_EQ(r0.late, 0);
    EXPECT_EQ(r1.late, 0);
    EXPECT_EQ(r2.late, 1);
    // The fix on time corrects the drift by a good part of its 0.5 m at t = 5 s ...
    EXPECT_LT(std::abs(r1.x_end - 10), std::abs(r0.x_end - 10) - 0.15);
    // ... and 2 s late it does the same (applied where it belongs, not at the robot's pose
    // of 7 s, which would pull the estimate back about 1.5 m).
    EXPECT_NEAR(r2.x_end, r1.x_end, c.agree_m);
  }
}

}  // namespace
}  // namespace wisp::test
