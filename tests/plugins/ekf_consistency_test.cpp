// Consistency of the EKF baseline (NEES, Bar-Shalom's Monte-Carlo test) on the simulator:
// N seeded runs of a short lap with wheel odometry and beacon ranges, the robot's
// [x, y, θ] error normalised by the filter's own covariance.
//
// - Localisation on the true beacon map (map.landmarks, held fixed), odometry covariance from
//   the simulator's own noise model: the model is right, so the filter must be consistent: at
//   each chosen time the NEES averaged over the N runs lies within the two-sided 95 % bounds
//   of χ²(N·3) / N.
// - The same through the odometry sensor plugin (plugins/odometry): its covariance is a
//   conservative approximation of the simulator's noise (isotropic translation where the
//   simulator draws distance noise only along the motion, 1 mm / 1 mrad floors per increment,
//   heading variance from the measured, noisy, angle), so the filter is under-confident
//   there; asserted: never over-confident.
// - Full SLAM (beacons unknown, trilaterated, in the state): reported, with a loose sanity
//   bound only. EKF SLAM linearises at its own estimate and is known to be over-confident
//   (Huang, Mourikis & Roumeliotis); plugins/ekf_baseline/README.md gives the figure and why.
#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "loader.hpp"
#include "wisp/estimator.hpp"
#include "wisp/sensor.hpp"
#include "wisp/source.hpp"

namespace wisp {
namespace {

constexpr int kRuns = 50;
constexpr int kDof = 3;
// Times (s) at which NEES is checked: through the lap, after the first corner.
const std::vector<double> kCheckTimes{30, 60, 90, 120};

// One lap of the 20 m × 10 m loop of config/sim_range.yaml, at low rates (fast).
std::string sim_yaml() {
  return "world: {waypoints: [[0, 0], [20, 0], [20, 10], [0, 10]]}\n"
         "robot: {speed_mps: 0.5, turn_rate_rps: 0.5, laps: 1}\n"
         "odometry: {rate_hz: 10, noise_trans: 0.02, noise_rot: 0.02, noise_rot_per_m: 0.005}\n"
         "beacons: {count: 6, margin_m: 3}\n"
         "range: {rate_hz: 1, sigma_m: 0.1, max_range_m: 30}\n"
         "groundtruth: {rate_hz: 1}\n";
}

// The simulator's odometry noise (plugins/sim/odometry_model.hpp): distance σ² = k_t²·s along
// the motion, heading σ² = k_r²·|Δθ| + k_rm²·s, per increment.
constexpr double kNoiseTrans = 0.02, kNoiseRot = 0.02, kNoiseRotPerM = 0.005;
// The odometry sensor is told the same numbers (as config/sim_range.yaml does).
const char* kOdometryYaml = "noise_trans: 0.02\nnoise_rot: 0.02\nnoise_rot_per_m: 0.005\n";

enum class Odometry {
  kSimulatorModel,  ///< increments with the simulator's own noise covariance (made here)
  kSensorPlugin,    ///< through plugins/odometry, as a run does
};

// The relative pose between two odometry poses with the covariance the simulator's noise
// model gives it: distance noise along the increment's direction, none across it.
RelativePose simulator_increment(double t_from, const Pose2& from, double t_to, const Pose2& to) {
  RelativePose m;
  m.t_from = t_from;
  m.t_to = t_to;
  const Pose2 d = from.between(to);
  m.delta = Pose3::from_pose2(d);
  const double ds = std::hypot(d.x, d.y);
  const double along = std::atan2(d.y, d.x);
  Eigen::Matrix2d R;
  R << std::cos(along), -std::sin(along), std::sin(along), std::cos(along);
  constexpr double kTiny = 1e-12;  // keeps the unmodelled axes invertible
  m.covariance = Matrix6d::Identity() * kTiny;
  m.covariance.topLeftCorner<2, 2>() =
      R * Eigen::Vector2d(kNoiseTrans * kNoiseTrans * ds + kTiny, kTiny).asDiagonal() *
      R.transpose();
  m.covariance(5, 5) = kNoiseRot * kNoiseRot * std::abs(d.theta) +
                       kNoiseRotPerM * kNoiseRotPerM * ds + kTiny;
  return m;
}
const char* kRangingYaml = "sigma_m: 0.1\n";


class Pipeline {
 public:
  Pipeline(PluginLoader& loader, uint64_t seed, bool known_map, Odometry odometry)
      : odometry_model_(odometry) {
    source_ = make<Source>(loader, "sim", PluginKind::kSource, sim_yaml(), "sources[0]",
                           derive_seed(seed, "sim"));
    odometry_ = make<Sensor>(loader, "odometry", PluginKind::kSensor, kOdometryYaml,
                             "sensors[0]", derive_seed(seed, "odometry"));
    ranging_ = make<Sensor>(loader, "ranging", PluginKind::kSensor, kRangingYaml, "sensors[1]",
                            derive_seed(seed, "ranging"));
    std::ostringstream ekf;
    ekf << "gate_probability: 1\n";  // no gate: rejecting the tails would bias the NEES down
    if (known_map) {
      ekf << "map:\n  landmarks:\n";
      for (const LandmarkEstimate& b : source_->groundtruth_landmarks())
        ekf << "    - {id: " << b.id << ", position: [" << std::setprecision(17)
            << b.position.x() << ", " << b.position.y() << "]}\n";
    }
    estimator_ = make<Estimator>(loader, "ekf", PluginKind::kEstimator, ekf.str(), "estimator",
                                 derive_seed(seed, "estimator"));
  }

  /// Runs to the end; NEES of the pose at every ground-truth time (after every sample of that
  /// time went through), keyed by time.
  std::map<double, double> run() {
    std::map<double, double> nees;
    std::optional<std::pair<double, Pose2>> truth;
    auto score = [&] {
      if (!truth) return;
      nees[std::round(truth->first * 1000) / 1000] = pose_nees(truth->second);
      truth.reset();
    };
    while (auto s = source_->next()) {
      if (truth && s->t > truth->first + 1e-9) score();
      if (const auto* gt = s->as<GroundTruthSample>()) {
        truth = {s->t, gt->pose.to_pose2()};
        continue;
      }
      if (odometry_model_ == Odometry::kSimulatorModel) {
        if (const auto* o = s->as<OdometrySample>()) {
          const Pose2 p = o->pose.to_pose2();
          if (last_odometry_) {
            estimator_->add(simulator_increment(last_odometry_->first, last_odometry_->second,
                                                s->t, p));
            estimator_->update();
          }
          last_odometry_ = {s->t, p};
          continue;
        }
      }
      for (Sensor* sensor : {odometry_.get(), ranging_.get()}) {
        if (!sensor->accepts(*s)) continue;
        SensorOutput out;
        sensor->process(*s, *estimator_, out);
        for (const Measurement& m : out.measurements) estimator_->add(m);
      }
      estimator_->update();
    }
    score();
    return nees;
  }

  const Metrics metrics() const { return estimator_->metrics(); }

 private:
  template <typename T>
  PluginHandle<T> make(PluginLoader& loader, const std::string& name, PluginKind kind,
                       const std::string& yaml, const std::string& path, uint64_t seed) {
    const FoundPlugin& p = loader.find(name, kind);
    auto root = std::make_shared<ConfigNode>(parse_config_string(yaml, name + ".yaml"));
    p.descriptor->schema().validate(*root, path);
    roots_.push_back(root);
    return loader.create<T>(p, Config(root, root.get(), path, seed));
  }

  // eᵀ P⁻¹ e over [x, y, θ], heading error wrapped.
  double pose_nees(const Pose2& truth) const {
    const Metrics m = estimator_->metrics();
    Eigen::Matrix3d P;
    P << m.at("robot_cov.x_x"), m.at("robot_cov.x_y"), m.at("robot_cov.x_theta"),
        m.at("robot_cov.x_y"), m.at("robot_cov.y_y"), m.at("robot_cov.y_theta"),
        m.at("robot_cov.x_theta"), m.at("robot_cov.y_theta"), m.at("robot_cov.theta_theta");
    const Pose2 est = estimator_->latest_pose()->pose.to_pose2();
    const Eigen::Vector3d e(est.x - truth.x, est.y - truth.y, wrap_angle(est.theta - truth.theta));
    return e.dot(P.ldlt().solve(e));
  }

  Odometry odometry_model_;
  std::optional<std::pair<double, Pose2>> last_odometry_;
  std::vector<std::shared_ptr<ConfigNode>> roots_;
  PluginHandle<Source> source_;
  PluginHandle<Sensor> odometry_, ranging_;
  PluginHandle<Estimator> estimator_;
};

struct Bounds {
  double lo, hi;
};
// Two-sided 95 % bounds of the N-run average NEES: χ²(N·dof) quantiles divided by N.
Bounds anees_bounds(int runs, int dof) {
  const boost::math::chi_squared chi2(runs * dof);
  return {boost::math::quantile(chi2, 0.025) / runs, boost::math::quantile(chi2, 0.975) / runs};
}

// Average NEES over the runs at each time.
std::map<double, double> average(const std::vector<std::map<double, double>>& runs) {
  std::map<double, double> sum;
  std::map<double, int> n;
  for (const auto& r : runs)
    for (const auto& [t, v] : r) {
      sum[t] += v;
      ++n[t];
    }
  for (auto& [t, v] : sum) v /= n[t];
  return sum;
}

std::vector<std::map<double, double>> monte_carlo(bool known_map, Odometry odometry) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  std::vector<std::map<double, double>> runs;
  for (int seed = 1; seed <= kRuns; ++seed)
    runs.push_back(Pipeline(loader, seed, known_map, odometry).run());
  return runs;
}

// Prints the check times and the fraction of all times within the bounds.
void report(const char* what, const std::map<double, double>& anees, const Bounds& b) {
  int inside = 0;
  double mean = 0;
  for (const auto& [t, v] : anees) {
    inside += v >= b.lo && v <= b.hi;
    mean += v;
  }
  std::cout << what << ": " << kRuns << " runs, 95% bounds of the average NEES [" << b.lo
            << ", " << b.hi << "] (chi2 " << kRuns * kDof << " dof / " << kRuns << ")\n";
  for (double t : kCheckTimes) std::cout << "  t = " << t << " s: " << anees.at(t) << "\n";
  std::cout << "  over all " << anees.size() << " times: mean " << mean / anees.size() << ", "
            << inside << " within the bounds\n";
}

TEST(EkfConsistency, LocalisationOnTheKnownBeaconMapIsConsistent) {
  const auto runs = monte_carlo(true, Odometry::kSimulatorModel);
  ASSERT_EQ(runs.size(), static_cast<size_t>(kRuns));
  const auto anees = average(runs);
  const Bounds b = anees_bounds(kRuns, kDof);
  report("localisation, known beacons, simulator's odometry covariance", anees, b);
  for (double t : kCheckTimes) {
    ASSERT_TRUE(anees.count(t)) << "no ground truth at t = " << t;
    EXPECT_GE(anees.at(t), b.lo) << "under-confident at t = " << t;
    EXPECT_LE(anees.at(t), b.hi) << "over-confident at t = " << t;
  }
}

// Through plugins/odometry the covariance is larger than the noise drawn (see the top): the
// filter is under-confident (measured: average NEES 2.0-2.4 at the check times, below the
// lower bound 2.36 at three of them), never over-confident.
TEST(EkfConsistency, LocalisationThroughTheOdometrySensorIsNotOverConfident) {
  const auto anees = average(monte_carlo(true, Odometry::kSensorPlugin));
  const Bounds b = anees_bounds(kRuns, kDof);
  report("localisation, known beacons, odometry sensor plugin", anees, b);
  for (double t : kCheckTimes) {
    ASSERT_TRUE(anees.count(t));
    EXPECT_LE(anees.at(t), b.hi) << "over-confident at t = " << t;
    EXPECT_GT(anees.at(t), 1.0) << "far more conservative than measured at t = " << t;
  }
}

// Reported, not asserted beyond a loose bound: EKF SLAM is over-confident by construction of
// its linearisation (see the README; measured: average NEES 2.4 at 30 s, 7.5-10.2 from 60 s
// on). The bound catches a broken filter, not the known effect.
TEST(EkfConsistency, SlamNeesIsReported) {
  const auto anees = average(monte_carlo(false, Odometry::kSimulatorModel));
  report("SLAM, beacons unknown, simulator's odometry covariance", anees,
         anees_bounds(kRuns, kDof));
  for (double t : kCheckTimes) {
    ASSERT_TRUE(anees.count(t));
    EXPECT_TRUE(std::isfinite(anees.at(t)));
    EXPECT_LT(anees.at(t), 100.0) << "t = " << t;
  }
}

}  // namespace
}  // namespace wisp
