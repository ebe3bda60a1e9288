// wifi_rssi speed bars, through the plugin as a run uses it, on a synthetic log-distance
// world: tracking one scan that hears 100 mapped APs (bar: <= 1 ms median; with the GP radio
// map, model.kind gp, <= 2 ms), and one mapping update that solves 2,000 APs from 50,000
// readings (bar: <= 1 s; with the GP map built too, <= 1 min).
//   ./build/bench/bench_wifi_speed
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>

#include "loader.hpp"
#include "wisp/residuals/rssi.hpp"
#include "wisp/sensor.hpp"

namespace {

using namespace wisp;

struct Harness {
  PluginLoader loader{{WISP_BUILD_PLUGIN_DIR}};
  PluginHandle<Sensor> sensor;
  NoEstimator est;
  explicit Harness(const std::string& yaml) {
    const FoundPlugin& p = loader.find("wifi_rssi", PluginKind::kSensor);
    ConfigNode n = parse_config_string(yaml, "bench.yaml");
    p.descriptor->schema().validate(n, "sensors[0]");
    auto root = std::make_shared<ConfigNode>(n);
    sensor = loader.create<Sensor>(p, Config(root, root.get(), "sensors[0]", 1));
  }
  void feed(const Sample& s) {
    SensorOutput out;
    sensor->process(s, est, out);
  }
};

Sample pose_sample(double t, const Eigen::Vector2d& p) {
  return {t, "survey_pose",
          GroundTruthSample{Pose3(Eigen::Vector3d(p.x(), p.y(), 0), Eigen::Quaterniond::Identity())}};
}

// `aps` APs on a square floor; each scan hears the `per_scan` nearest at log-distance RSSI.
struct World {
  std::vector<Eigen::Vector2d> aps;
  double side;
  std::mt19937_64 rng{3};
  World(int n, double side_m) : side(side_m) {
    std::uniform_real_distribution<double> u(0, side);
    for (int i = 0; i < n; ++i) aps.emplace_back(u(rng), u(rng));
  }
  Sample scan(double t, const Eigen::Vector2d& at, size_t per_scan) {
    std::vector<std::pair<double, int>> by_d;
    for (size_t i = 0; i < aps.size(); ++i) by_d.emplace_back((aps[i] - at).norm(), int(i));
    std::partial_sort(by_d.begin(), by_d.begin() + std::min(per_scan, by_d.size()), by_d.end());
    std::normal_distribution<double> noise(0, 4);
    WifiScan s;
    for (size_t k = 0; k < per_scan && k < by_d.size(); ++k) {
      const double d = std::sqrt(by_d[k].first * by_d[k].first + 1);
      s.readings.push_back({"ap" + std::to_string(by_d[k].second), "",
                            std::max(-119.0, path_loss_dbm(-40.0, 2.5, d, 1.0) + noise(rng)), 2437, 0});
    }
    return {t, "wifi", s};
  }
  Eigen::Vector2d random_point() {
    std::uniform_real_distribution<double> u(0, side);
    return {u(rng), u(rng)};
  }
};

const char* model_key(const benchmark::State& state) {
  return state.range(0) ? "model: {kind: gp}\n" : "";
}

// Tracking is timed on a GP whose hyperparameters are given: choosing them (64 candidate
// triples over every AP's cells) belongs to mapping, which the mapping bench times, and would
// make each repetition's survey take minutes.
const char* fixed_hyperparameters(const benchmark::State& state) {
  return state.range(0) ? "gp: {length_m: [8], signal_sigma_db: [5], noise_sigma_db: [5]}\n" : "";
}

void BM_TrackOneScanOf100Aps(benchmark::State& state) {
  World w(100, 60);
  Harness h(std::string("rssi_threshold_dbm: -200\nfingerprint: {enabled: false}\n") +
            model_key(state) + fixed_hyperparameters(state));
  double t = 0;
  for (int i = 0; i < 400; ++i) {  // survey: every AP well mapped
    const auto p = w.random_point();
    h.feed(pose_sample(t += 1, p));
    h.feed(w.scan(t, p, 100));
  }
  std::vector<Sample> queries;
  for (int i = 0; i < 200; ++i) queries.push_back(w.scan(0, w.random_point(), 100));
  size_t q = 0;
  h.feed([&] { Sample s = queries[0]; s.t = t += 100; return s; }());  // full solve now
  for (auto _ : state) {
    Sample s = queries[q++ % queries.size()];
    s.t = t += 100;  // far apart: the previous fix is not reused as a start
    SensorOutput out;
    h.sensor->process(s, h.est, out);
    benchmark::DoNotOptimize(out);
  }
  const Metrics m = h.sensor->metrics();
  state.counters["aps"] = m.at("aps");
  state.counters["track_ms_median"] = m.at("timing.track_ms_median");
}

void BM_MappingUpdate2000Aps50000Readings(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    World w(2000, 400);
    // update_every huge: readings only accumulate; finish() is the one update timed.
    Harness h(std::string("rssi_threshold_dbm: -200\nfingerprint: {enabled: false}\n"
                          "mapping: {update_every: 1000000000}\n") + model_key(state));
    double t = 0;
    for (int i = 0; i < 2500; ++i) {  // 2,500 scans x 20 APs = 50,000 readings
      const auto p = w.random_point();
      h.feed(pose_sample(t += 1, p));
      h.feed(w.scan(t, p, 20));
    }
    const Sample first_tracked = w.scan(t + 100, w.random_point(), 20);
    state.ResumeTiming();
    SensorOutput out;
    // The first scan after the survey brings the map up to date (and builds the GP map).
    h.sensor->process(first_tracked, h.est, out);
    state.PauseTiming();
    const Metrics m = h.sensor->metrics();
    state.counters["aps"] = m.at("aps");
    state.counters["readings"] = m.at("mapping_readings");
    state.ResumeTiming();
  }
}

BENCHMARK(BM_TrackOneScanOf100Aps)->ArgName("gp")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->Repetitions(5)
    ->ComputeStatistics("median", [](const std::vector<double>& v) {
      auto c = v;
      std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
      return c[c.size() / 2];
    });
BENCHMARK(BM_MappingUpdate2000Aps50000Readings)->ArgName("gp")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
