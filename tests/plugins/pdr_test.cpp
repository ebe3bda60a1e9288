// The pdr sensor through the loader: step counts on a synthetic accelerometer trace of known
// steps, the heading through a synthetic rotation-vector turn, each step's covariance by hand,
// breaks between walks, and a run without IMU samples.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "datasets_support.hpp"
#include "wisp/sensor.hpp"

namespace wisp::test {
namespace {

PluginHandle<Sensor> make_pdr(const std::string& yaml) {
  return make_plugin<Sensor>("pdr", PluginKind::kSensor, yaml, "sensors[0]");
}

// The phone lies flat, its top edge (+y) pointing at `yaw` (counter-clockwise from east).
Eigen::Quaterniond flat_at(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw - M_PI / 2, Eigen::Vector3d::UnitZ()));
}

// 50 Hz IMU samples of a walker: `cadence_hz` bounces of `amplitude` m/s² while walking,
// still before `walk_from` and after `walk_to`, heading `yaw(t)`, seeded jitter.
struct Walker {
  double cadence_hz = 1.8, amplitude = 2.0, walk_from = 0, walk_to = 1e9;
  std::function<double(double)> yaw = [](double) { return M_PI / 2; };
  std::mt19937_64 rng{7};

  Sample at(double t) {
    std::normal_distribution<double> jitter(0, 0.05);
    const bool walking = t >= walk_from && t < walk_to;
    // A walker starts and stops over half a second, not within a bounce.
    const double envelope = std::clamp(std::min(t - walk_from, walk_to - t) / 0.5, 0.0, 1.0);
    const double bounce =
        walking ? envelope * amplitude * std::sin(2 * M_PI * cadence_hz * (t - walk_from)) : 0.0;
    ImuSample imu;
    const Eigen::Quaterniond q = flat_at(yaw(t));
    // Flat: device z is the world's up, so the bounce is along device z.
    imu.accelerometer = Eigen::Vector3d(jitter(rng), jitter(rng), 9.80665 + bounce + jitter(rng));
    const double h = 1e-3;
    imu.gyroscope = Eigen::Vector3d(0, 0, (yaw(t + h) - yaw(t - h)) / (2 * h));
    imu.orientation = q;
    return {t, "imu", imu};
  }
};

struct PdrOutput {
  std::vector<RelativePose> steps;
  std::vector<PoseFix> fixes;
  std::vector<HealthReport> health;
};

PdrOutput feed(Sensor& pdr, const std::vector<Sample>& samples) {
  NoEstimator est;
  PdrOutput run;
  for (const Sample& s : samples) {
    if (!pdr.accepts(s)) continue;
    SensorOutput out;
    pdr.process(s, est, out);
    for (const auto& m : out.measurements) {
      if (const auto* r = std::get_if<RelativePose>(&m)) run.steps.push_back(*r);
      if (const auto* f = std::get_if<PoseFix>(&m)) run.fixes.push_back(*f);
    }
    run.health.insert(run.health.end(), out.health.begin(), out.health.end());
  }
  return run;
}

std::vector<Sample> trace(Walker& w, double t0, double t1) {
  std::vector<Sample> s;
  const int n = int(std::lround((t1 - t0) / 0.02));
  for (int i = 0; i < n; ++i) s.push_back(w.at(t0 + 0.02 * i));
  return s;
}

Pose3 compose(const std::vector<RelativePose>& steps) {
  Pose3 p;
  for (const auto& s : steps) p = p.compose(s.delta);
  return p;
}

TEST(PdrSteps, CountsTheStepsOfASyntheticWalkAndNoneWhileStill) {
  auto pdr = make_pdr("");
  Walker w;
  w.walk_from = 5;
  w.walk_to = 25;  // 20 s at 1.8 steps a second: 36 steps
  feed(*pdr, trace(w, 0, 30));
  const double steps = pdr->metrics().at("steps");
  EXPECT_GE(steps, 35);  // the first bounce may go into the filters' settling
  EXPECT_LE(steps, 36);
}

TEST(PdrSteps, ATremorBelowAStepsSwingIsNoStep) {
  auto pdr = make_pdr("");
  Walker w;
  w.amplitude = 0.3;  // 0.6 m/s² peak to peak: below step.min_swing_mps2
  feed(*pdr, trace(w, 0, 20));
  EXPECT_EQ(pdr->metrics().at("steps"), 0);
}

TEST(PdrSteps, StrideFollowsWeinbergsModel) {
  auto pdr = make_pdr("stride: {weinberg_k: 0.4}");
  Walker w;
  feed(*pdr, trace(w, 0, 20));
  // A sinusoid of amplitude A swings 2A from valley to peak (less a little through the
  // low-pass at 1.8 Hz): stride = K (2A)^(1/4) = 0.4 * 4^(1/4) = 0.566 m.
  EXPECT_NEAR(pdr->metrics().at("stride_mean_m"), 0.4 * std::pow(4.0, 0.25), 0.03);
}

TEST(PdrHeading, FollowsASyntheticRotationVectorTurnOfNinetyDegrees) {
  auto pdr = make_pdr("");
  Walker w;
  // North for 10 s, a left turn of 90° over 2 s, then west for 10 s.
  w.yaw = [](double t) {
    const double u = std::clamp((t - 10) / 2, 0.0, 1.0);
    return M_PI / 2 + u * M_PI / 2;
  };
  const PdrOutput run = feed(*pdr, trace(w, 0, 22));
  ASSERT_GT(run.steps.size(), 30u);
  const Pose3 end = compose(run.steps);
  // The deltas are in the first pose's frame (facing north): a left turn is +90°.
  EXPECT_NEAR(end.to_pose2().theta, M_PI / 2, 0.02);
  // 10 s ahead (along x of the first pose), then 10 s to its left (+y), 0.57 m a step.
  EXPECT_NEAR(end.t.x(), end.t.y(), 0.15 * end.t.x());
  EXPECT_GT(end.t.x(), 8.0);
}

TEST(PdrHeading, AGyroscopeAloneCarriesTheHeadingBetweenRotationVectors) {
  auto pdr = make_pdr("heading: {gyro_time_constant_s: 1000}");
  Walker w;
  w.yaw = [](double t) { return M_PI / 2 + 0.1 * t; };  // a steady left curve, 0.1 rad/s
  auto samples = trace(w, 0, 10);
  // Rotation vectors only every 5 s; the gyroscope is there at every sample.
  for (size_t i = 0; i < samples.size(); ++i) {
    auto imu = std::get<ImuSample>(samples[i].payload);
    if (i % 250 != 0) imu.orientation.reset();
    samples[i].payload = imu;
  }
  const PdrOutput run = feed(*pdr, samples);
  ASSERT_FALSE(run.steps.empty());
  // From the first step to the last, about 9.5 s of turning at 0.1 rad/s.
  const double turned = compose(run.steps).to_pose2().theta;
  const double span = run.steps.back().t_to - run.steps.front().t_from;
  EXPECT_NEAR(turned, 0.1 * span, 0.02);
}

TEST(PdrCovariance, OneStepIsStrideAndDirectionNoiseInItsStartFrame) {
  auto pdr = make_pdr("noise: {stride_fraction: 0.2, direction_rad: 0.05, min_sigma_m: 0.01, "
                      "heading_rad_per_sqrt_s: 0.04, min_sigma_rad: 0.001}");
  Walker w;
  w.yaw = [](double) { return 0.3; };
  const PdrOutput run = feed(*pdr, trace(w, 0, 10));
  ASSERT_GT(run.steps.size(), 5u);
  const RelativePose& s = run.steps[5];
  const double L = s.delta.t.norm();
  // Straight ahead in the start frame: along x.
  EXPECT_NEAR(s.delta.t.y(), 0.0, 1e-3 * L);
  EXPECT_NEAR(s.covariance(0, 0), std::pow(0.2 * L, 2) + 1e-4, 1e-9);
  EXPECT_NEAR(s.covariance(1, 1), std::pow(0.05 * L, 2) + 1e-4, 1e-9);
  EXPECT_NEAR(s.covariance(0, 1), 0.0, 1e-9);
  const double dt = s.t_to - s.t_from;
  EXPECT_NEAR(s.covariance(5, 5), 0.04 * 0.04 * dt + 1e-6, 1e-9);
  // Steps chain: each starts where the last ended.
  for (size_t i = 1; i < run.steps.size(); ++i)
    EXPECT_DOUBLE_EQ(run.steps[i].t_from, run.steps[i - 1].t_to);
}

TEST(PdrCuts, AMeasurementEndsAtEveryCutSample) {
  auto pdr = make_pdr("cut_streams: [wifi]");
  Walker w;
  auto samples = trace(w, 0, 10);
  std::vector<Sample> merged;
  for (size_t i = 0; i < samples.size(); ++i) {
    merged.push_back(samples[i]);
    // A scan every 2 s from 2 s on, between two IMU samples.
    if (i % 100 == 0 && i > 0) merged.push_back({samples[i].t + 0.01, "wifi", WifiScan{}});
  }
  const PdrOutput run = feed(*pdr, merged);
  size_t cut = 0;
  for (const auto& s : run.steps)
    for (const auto& m : merged)
      if (m.stream == "wifi" && s.t_to == m.t) ++cut;
  EXPECT_EQ(cut, 4u);  // scans at 2.01, 4.01, 6.01, 8.01 s
}

TEST(PdrBreaks, APauseInTheImuBreaksTheChainWithAnUnknownMotion) {
  auto pdr = make_pdr("");
  Walker w;
  auto samples = trace(w, 0, 10);
  for (Sample s : trace(w, 30, 40)) samples.push_back(s);
  const PdrOutput run = feed(*pdr, samples);
  EXPECT_EQ(pdr->metrics().at("breaks"), 1);
  size_t loose = 0;
  for (const auto& s : run.steps)
    if (s.covariance(0, 0) >= 1000.0 * 1000.0) {
      ++loose;
      EXPECT_LT(s.t_from, 10.0);
      EXPECT_GE(s.t_to, 30.0);
    }
  EXPECT_EQ(loose, 1u);
}

TEST(PdrAbsoluteHeading, OneHeadingFixAtTheFirstCutOfEachWalk) {
  auto pdr = make_pdr("cut_streams: [wifi]\nabsolute_heading: {sigma_rad: 0.15}");
  Walker w;
  w.yaw = [](double) { return 1.0; };
  std::vector<Sample> samples;
  for (double t0 : {0.0, 30.0}) {
    const auto walk = trace(w, t0, t0 + 10);
    for (size_t i = 0; i < walk.size(); ++i) {
      samples.push_back(walk[i]);
      if (i % 100 == 0 && i > 0) samples.push_back({walk[i].t + 0.01, "wifi", WifiScan{}});
    }
  }
  const PdrOutput run = feed(*pdr, samples);
  ASSERT_EQ(run.fixes.size(), 2u);
  for (const PoseFix& f : run.fixes) {
    EXPECT_NEAR(f.pose.to_pose2().theta, 1.0, 1e-3);
    EXPECT_NEAR(f.information(5, 5), 1.0 / (0.15 * 0.15), 1e-9);
    EXPECT_EQ((f.information.topLeftCorner<5, 5>().norm()), 0.0);
  }
}

TEST(PdrRobustness, NonFiniteImuPartsAreLeftOutAndTheStepsStayFinite) {
  auto pdr = make_pdr("");
  Walker w;
  auto samples = trace(w, 0, 20);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 100; i < samples.size(); i += 97) {
    auto imu = std::get<ImuSample>(samples[i].payload);
    imu.accelerometer = Eigen::Vector3d(nan, 0, 9.8);
    imu.gyroscope = Eigen::Vector3d(0, 0, nan);
    imu.orientation = Eigen::Quaterniond(nan, 0, 0, 0);
    samples[i].payload = imu;
  }
  const PdrOutput run = feed(*pdr, samples);
  ASSERT_GT(run.steps.size(), 30u);
  for (const auto& s : run.steps) {
    ASSERT_TRUE(s.delta.t.allFinite());
    ASSERT_TRUE(s.covariance.allFinite());
  }
}

TEST(PdrWithoutImu, EmitsNothingAndSaysSoOnce) {
  auto pdr = make_pdr("cut_streams: [wifi]");
  std::vector<Sample> scans;
  for (int i = 0; i < 20; ++i) scans.push_back({double(i), "wifi", WifiScan{}});
  testing::internal::CaptureStderr();
  const PdrOutput run = feed(*pdr, scans);
  NoEstimator est;
  SensorOutput out;
  pdr->finish(est, out);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(run.steps.empty());
  EXPECT_TRUE(out.measurements.empty());
  EXPECT_EQ(pdr->metrics().at("cuts_without_imu"), 20);
  const size_t first = err.find("warning: pdr:");
  ASSERT_NE(first, std::string::npos) << err;
  EXPECT_EQ(err.find("warning: pdr:", first + 1), std::string::npos) << err;
  EXPECT_NE(err.find("20 samples of wifi"), std::string::npos) << err;
}

}  // namespace
}  // namespace wisp::test
