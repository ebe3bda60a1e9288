// Rendering speed of the simulator's RGB-D camera at 640x480 on the default corridor world,
// one core: frames a second (items_per_second). The bar is >= 200.
//   ./build/bench/bench_sim_render
#include <benchmark/benchmark.h>

#include "loader.hpp"
#include "wisp/source.hpp"

namespace {

wisp::PluginHandle<wisp::Source> make(wisp::PluginLoader& loader, const std::string& yaml) {
  auto root = std::make_shared<wisp::ConfigNode>(wisp::parse_config_string(yaml, "bench.yaml"));
  const wisp::FoundPlugin& p = loader.find("sim", wisp::PluginKind::kSource);
  p.descriptor->schema().validate(*root, "sim");
  return loader.create<wisp::Source>(p, wisp::Config(root, root.get(), "sim", 1));
}

// Only frames matter: odometry at its minimum rate, no WiFi, no beacons, a fast camera.
void BM_SimRender640x480(benchmark::State& state) {
  wisp::PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto sim = make(loader, std::string("world: {file: ") + WISP_SOURCE_DIR +
                              "/config/worlds/corridor.yaml, waypoints: [[5.2, 5.2], [36.8, 5.2], "
                              "[36.8, 15.8], [5.2, 15.8]]}\nrobot: {speed_mps: 0.6, laps: 20}\n"
                              "odometry: {rate_hz: 1}\nrange: {enabled: false}\n"
                              "groundtruth: {rate_hz: 1, at_frames: false}\n"
                              "camera: {enabled: true, rate_hz: 200}\n");
  size_t frames = 0;
  for (auto _ : state) {
    while (auto s = sim->next()) {
      if (s->as<wisp::RgbdFrame>()) {
        benchmark::DoNotOptimize(s->payload);
        ++frames;
        break;
      }
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(frames));
  state.counters["fps"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimRender640x480)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
