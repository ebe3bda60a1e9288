// EKF update cost with 100 APs in the state (issue bar: <= 0.2 ms per update), through the
// plugin as a run uses it, next to the textbook dense Joseph-form update on a state of the same
// size (the baseline the EKF's expanded O(n^2) form replaces), measured in one run.
//   ./build/bench/bench_ekf_update
#include <benchmark/benchmark.h>

#include <random>

#include "loader.hpp"
#include "wisp/estimator.hpp"
#include "wisp/residuals/rssi.hpp"

namespace {

constexpr int kAps = 100;

struct World {
  std::vector<Eigen::Vector2d> aps;
  World() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-30, 30);
    for (int i = 0; i < kAps; ++i) aps.emplace_back(u(rng), u(rng));
  }
  double rssi(int i, const Eigen::Vector2d& p) const {
    const double d = std::sqrt((aps[i] - p).squaredNorm() + 0.25);
    return wisp::path_loss_dbm(-40.0, 2.0, d, 1.0);
  }
};

// An EKF with every AP initialised: the robot drives a spiral, hearing every AP each step.
struct LoadedEkf {
  wisp::PluginLoader loader{{WISP_BUILD_PLUGIN_DIR}};
  std::shared_ptr<wisp::ConfigNode> root;
  wisp::PluginHandle<wisp::Estimator> ekf;
  World world;
  double t = 0;
  Eigen::Vector2d p{0, 0};
  double heading = 0;

  LoadedEkf() {
    const auto& plugin = loader.find("ekf", wisp::PluginKind::kEstimator);
    root = std::make_shared<wisp::ConfigNode>(
        wisp::parse_config_string("prefilter: {enabled: false}\n", "bench.yaml"));
    plugin.descriptor->schema().validate(*root, "estimator");
    ekf = loader.create<wisp::Estimator>(plugin, wisp::Config(root, root.get(), "estimator", 1));
    for (int k = 0; k < 400; ++k) step(true);
  }
  void step(bool all) {
    wisp::RelativePose m;
    m.t_from = t;
    m.t_to = t += 0.1;
    const double turn = 0.08;
    m.delta = wisp::Pose3::from_pose2(wisp::Pose2(0.3, 0, turn));
    m.covariance = wisp::Matrix6d::Identity() * 1e-4;
    ekf->add(m);
    heading += turn;
    p += 0.3 * Eigen::Vector2d(std::cos(heading - turn), std::sin(heading - turn));
    for (int i = 0; i < (all ? kAps : 1); ++i)
      ekf->add(wisp::Rssi{t, "ap" + std::to_string(i), world.rssi(i, p), 4.0});
  }
};

void BM_EkfRssiUpdate100Aps(benchmark::State& state) {
  LoadedEkf e;
  int i = 0;
  for (auto _ : state) {
    const int ap = i++ % kAps;
    e.ekf->add(wisp::Rssi{e.t, "ap" + std::to_string(ap), e.world.rssi(ap, e.p), 4.0});
  }
  state.counters["state_size"] = e.ekf->metrics().at("state_size");
  state.counters["aps"] = e.ekf->metrics().at("landmarks");
}
BENCHMARK(BM_EkfRssiUpdate100Aps)->Unit(benchmark::kMicrosecond);

// Baseline: P = (I − K H) P (I − K H)ᵀ + K R Kᵀ with dense n × n products, n = 3 + 2·100.
void BM_DenseJosephUpdate203(benchmark::State& state) {
  const int n = 3 + 2 * kAps;
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd P = A * A.transpose() / n + Eigen::MatrixXd::Identity(n, n);
  Eigen::RowVectorXd H = Eigen::RowVectorXd::Zero(n);
  H(0) = 0.3;
  H(1) = -0.2;
  H(5) = -0.3;
  H(6) = 0.2;
  for (auto _ : state) {
    const double S = (H * P * H.transpose())(0, 0) + 1.0;
    const Eigen::VectorXd K = P * H.transpose() / S;
    const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(n, n) - K * H;
    Eigen::MatrixXd Pn = IKH * P * IKH.transpose() + K * K.transpose();
    benchmark::DoNotOptimize(Pn.data());
  }
}
BENCHMARK(BM_DenseJosephUpdate203)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
