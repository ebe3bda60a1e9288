// Particle-filter speed, through the plugin as a run uses it: one scan of 100 known APs
// (100 Rssi and the update: weighing, normalising, the summary, resampling when due) plus the
// odometry step before it, on a 60 m x 60 m floor with 40 walls, with and without the
// multi-wall radio term (its losses cached per AP and 0.5 m cell). Bar: 4,000 particles,
// 100 APs a scan <= 20 ms on one core. The table scales particles and threads;
// us_per_particle compares the rows.
//   ./build/bench/bench_pf_speed
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "loader.hpp"
#include "wisp/estimator.hpp"

namespace {

using namespace wisp;
namespace fs = std::filesystem;

struct Floor {
  std::string dir = (fs::temp_directory_path() / "wisp_bench_pf").string();
  std::vector<Eigen::Vector2d> aps;
  Floor() {
    fs::create_directories(dir);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 60);
    std::ofstream map(dir + "/aps.csv");
    map << "id,x,y,p0_dbm,eta\n";
    for (int i = 0; i < 100; ++i) {
      aps.emplace_back(u(rng), u(rng));
      map << "ap" << i << "," << aps.back().x() << "," << aps.back().y() << ",-40,2.2\n";
    }
    std::ofstream plan(dir + "/plan.yaml");
    plan << "walls:\n  - {points: [[0, 0], [60, 0], [60, 60], [0, 60]], closed: true}\n";
    for (int i = 1; i < 40; ++i) {
      const double c = 1.5 * i;
      plan << "  - {points: [[" << c << ", " << (i % 2 ? 0 : 10) << "], [" << c << ", "
           << (i % 2 ? 50 : 60) << "]]}\n";
    }
  }
};

const Floor& floor_() {
  static const Floor f;
  return f;
}

PluginLoader& loader() {
  static PluginLoader l({WISP_BUILD_PLUGIN_DIR});
  return l;
}

PluginHandle<Estimator> make_pf(int particles, int threads, bool walls) {
  const FoundPlugin& p = loader().find("pf", PluginKind::kEstimator);
  const std::string yaml = "particles: " + std::to_string(particles) + "\nthreads: " +
                           std::to_string(threads) + "\nfloor_plan: {file: " + floor_().dir +
                           "/plan.yaml}\nmap: {file: " + floor_().dir + "/aps.csv}\nradio: {walls: " + (walls ? "true" : "false") + "}\n";
  ConfigNode n = parse_config_string(yaml, "bench.yaml");
  p.descriptor->schema().validate(n, "estimator");
  auto root = std::make_shared<ConfigNode>(n);
  return loader().create<Estimator>(p, Config(root, root.get(), "estimator", 1));
}

void BM_PfScanOf100Aps(benchmark::State& state) {
  const int particles = int(state.range(0)), threads = int(state.range(1));
  const bool walls = state.range(2) != 0;
  auto pf = make_pf(particles, threads, walls);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0, 4);
  double t = 0;
  const Eigen::Vector2d at(20, 30);
  for (auto _ : state) {
    RelativePose step;
    step.t_from = t;
    step.t_to = t + 1;
    step.delta = Pose3::from_pose2(Pose2(0.5, 0, 0));
    step.covariance = Matrix6d::Identity() * 0.01;
    pf->add(step);
    t += 1;
    for (size_t i = 0; i < floor_().aps.size(); ++i) {
      const double d = std::hypot((floor_().aps[i] - at).norm(), 1.0);
      pf->add(Rssi{t, "ap" + std::to_string(i), -40 - 22 * std::log10(d) + noise(rng), 6.0});
    }
    pf->update();
  }
  state.counters["particles"] = particles;
  state.counters["threads"] = threads;
  state.counters["radio_walls"] = walls;
  state.counters["us_per_particle"] = benchmark::Counter(
      double(state.iterations()) * particles * 1e-6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PfScanOf100Aps)
    ->ArgsProduct({{1000, 4000, 16000}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
