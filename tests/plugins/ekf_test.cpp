// The EKF baseline: equal to the closed-form Kalman filter where the model is linear, and
// never NaN on hostile input.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "loader.hpp"
#include "wisp/error.hpp"
#include "wisp/estimator.hpp"

namespace wisp {
namespace {

struct Ekf {
  PluginLoader loader{{WISP_BUILD_PLUGIN_DIR}};
  std::shared_ptr<ConfigNode> root;
  PluginHandle<Estimator> est;
  explicit Ekf(const std::string& yaml) {
    const FoundPlugin& p = loader.find("ekf", PluginKind::kEstimator);
    root = std::make_shared<ConfigNode>(parse_config_string(yaml, "ekf_test.yaml"));
    p.descriptor->schema().validate(*root, "estimator");
    est = loader.create<Estimator>(p, Config(root, root.get(), "estimator", 1));
  }
};

PoseFix fix_at(double t, double x, double y, double sigma) {
  PoseFix f;
  f.t = t;
  f.pose.t = Eigen::Vector3d(x, y, 0);
  f.information.setZero();
  f.information(0, 0) = f.information(1, 1) = 1.0 / (sigma * sigma);
  return f;
}

// Position fixes with a random-walk motion model are linear-Gaussian: the EKF must be the
// Kalman filter, computed here from the textbook equations.
TEST(EkfLinear, PositionFixesWithRandomWalkEqualTheKalmanFilter) {
  const double q = 0.3, r = 0.8;
  std::ostringstream yaml;
  yaml << "process_noise: {sigma_xy_m: " << q << ", sigma_theta_rad: 0.01}\n"
       << "gate_probability: 1\n";
  Ekf ekf(yaml.str());
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  // The first fix starts the filter at it with σ = r.
  ekf.est->add(fix_at(0.0, 1.0, -1.0, r));
  Eigen::Vector2d x(1.0, -1.0);
  Eigen::Matrix2d P = Eigen::Matrix2d::Identity() * r * r;
  for (int k = 1; k <= 40; ++k) {
    const double t = 0.5 * k;
    const Eigen::Vector2d z(1.0 + 0.1 * k + r * n(rng), -1.0 + 0.05 * k + r * n(rng));
    ekf.est->add(fix_at(t, z.x(), z.y(), r));
    ekf.est->update();
    // Predict over dt = 0.5 s, then update with H = I, R = r² I.
    P += Eigen::Matrix2d::Identity() * q * q * 0.5;
    const Eigen::Matrix2d K = P * (P + Eigen::Matrix2d::Identity() * r * r).inverse();
    x += K * (z - x);
    P = (Eigen::Matrix2d::Identity() - K) * P;
    const auto pose = ekf.est->latest_pose();
    ASSERT_TRUE(pose);
    EXPECT_NEAR(pose->pose.t.x(), x.x(), 1e-9) << "step " << k;
    EXPECT_NEAR(pose->pose.t.y(), x.y(), 1e-9) << "step " << k;
  }
  // Its information is the Kalman filter's: 1 / the largest variance (heading's is larger, so
  // compare the position block through the smallest eigenvalue only when it is the bound).
  EXPECT_GT(ekf.est->smallest_eigenvalue(), 0.0);
}

// Pure translation along a known heading is linear too: x' = x + R(θ0)·d.
TEST(EkfLinear, TranslationOdometryAtKnownHeadingEqualsTheKalmanFilter) {
  Ekf ekf("initial: {sigma_xy_m: 0.5, sigma_theta_rad: 1e-9}\ngate_probability: 1\n");
  const double qd = 0.05, r = 0.3;
  Eigen::Vector2d x(0, 0);
  Eigen::Matrix2d P = Eigen::Matrix2d::Identity() * 0.25;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  double t = 0;
  for (int k = 0; k < 30; ++k) {
    RelativePose m;
    m.t_from = t;
    m.t_to = t += 0.1;
    m.delta.t = Eigen::Vector3d(0.2, 0.05, 0);
    m.covariance = Matrix6d::Identity() * 1e-18;
    m.covariance(0, 0) = m.covariance(1, 1) = qd * qd;
    ekf.est->add(m);
    x += Eigen::Vector2d(0.2, 0.05);
    P += Eigen::Matrix2d::Identity() * qd * qd;
    if (k % 3 == 2) {
      const Eigen::Vector2d z = x + Eigen::Vector2d(r * n(rng), r * n(rng));
      ekf.est->add(fix_at(t, z.x(), z.y(), r));
      const Eigen::Matrix2d K = P * (P + Eigen::Matrix2d::Identity() * r * r).inverse();
      x += K * (z - x);
      P = (Eigen::Matrix2d::Identity() - K) * P;
    }
    ekf.est->update();
    const auto pose = ekf.est->latest_pose();
    EXPECT_NEAR(pose->pose.t.x(), x.x(), 1e-7) << "step " << k;
    EXPECT_NEAR(pose->pose.t.y(), x.y(), 1e-7) << "step " << k;
  }
}

TEST(EkfRobustness, DegenerateAndHostileInputNeverGivesNaN) {
  Ekf ekf("");
  RelativePose m;
  m.t_to = 0.1;
  m.delta.t = Eigen::Vector3d(0.1, 0, 0);
  m.covariance = Matrix6d::Identity() * 1e-4;
  ekf.est->add(m);
  PoseFix bad = fix_at(0.2, std::nan(""), 0, 1.0);
  ekf.est->add(bad);  // refused, counted
  ekf.est->add(Rssi{0.3, "ap", -50, 4});  // buffered: one reading fixes nothing
  ekf.est->add(Range{0.3, "b", 1e300, 0.1});
  ekf.est->update();
  const auto pose = ekf.est->latest_pose();
  ASSERT_TRUE(pose);
  EXPECT_TRUE(pose->pose.t.allFinite());
  const Metrics metrics = ekf.est->metrics();
  EXPECT_EQ(metrics.at("updates.pose_fix.failed"), 1.0);
}

// Known landmarks (map.landmarks): ranges to three fixed beacons locate a robot that starts
// with a wide prior; held fixed they stay exactly where given, with a prior they move little.
TEST(EkfKnownMap, RangesToKnownBeaconsLocateTheRobot) {
  const std::string map =
      "map:\n  landmarks:\n"
      "    - {id: a, position: [0, 5]}\n"
      "    - {id: b, position: [6, -2]}\n"
      "    - {id: c, position: [-4, -3]}\n";
  for (const double sigma : {0.0, 0.05}) {
    SCOPED_TRACE("map.sigma_m " + std::to_string(sigma));
    std::ostringstream yaml;
    yaml << "initial: {sigma_xy_m: 3, sigma_theta_rad: 0.01}\nprocess_noise: {sigma_xy_m: 0.001}\n"
         << map << "  sigma_m: " << sigma << "\n";
    Ekf ekf(yaml.str());
    const Eigen::Vector2d truth(1.0, 0.5);  // the filter starts at the origin
    const std::vector<std::pair<std::string, Eigen::Vector2d>> beacons{
        {"a", {0, 5}}, {"b", {6, -2}}, {"c", {-4, -3}}};
    for (int k = 0; k < 30; ++k)
      for (const auto& [id, p] : beacons) ekf.est->add(Range{0.1 * k, id, (p - truth).norm(), 0.05});
    ekf.est->update();
    const auto pose = ekf.est->latest_pose();
    ASSERT_TRUE(pose);
    EXPECT_NEAR(pose->pose.t.x(), truth.x(), 0.02);
    EXPECT_NEAR(pose->pose.t.y(), truth.y(), 0.02);
    const auto lms = ekf.est->landmarks();
    ASSERT_EQ(lms.size(), 3u);
    EXPECT_EQ(lms[0].id, "a");
    EXPECT_NEAR(lms[0].position.y(), 5.0, sigma > 0 ? 0.1 : 0.0);
    const Metrics m = ekf.est->metrics();
    EXPECT_EQ(m.at("landmarks"), 3.0);
    EXPECT_EQ(m.at("landmarks_fixed"), sigma > 0 ? 0.0 : 3.0);
    EXPECT_EQ(m.at("updates.range.applied"), 90.0);
    EXPECT_LT(m.at("robot_cov.x_x"), 0.01);
  }
}

TEST(EkfKnownMap, MalformedLandmarkIsAConfigErrorAtItsKey) {
  try {
    Ekf ekf("map:\n  landmarks:\n    - {id: a, position: [1, 2, 3]}\n");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ekf_test.yaml:3"), std::string::npos) << what;
    EXPECT_NE(what.find("position"), std::string::npos) << what;
    EXPECT_NE(what.find("expected [x, y]"), std::string::npos) << what;
  }
  try {
    Ekf ekf("map:\n  landmarks:\n    - {id: a, positon: [1, 2]}\n");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("positon: unknown key"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wisp
