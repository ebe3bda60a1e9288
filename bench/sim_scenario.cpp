// The full default scenario (config/sim_corridor.yaml: two laps, ~5 minutes of robot time,
// 50 Hz odometry, 1 Hz WiFi from 300 APs, 15 Hz 640x480 RGB-D) simulated end to end: every
// sample yielded, nothing written. The bar is <= 30 s on the 2-core machine.
//   ./build/bench/bench_sim_scenario
#include <benchmark/benchmark.h>

#include "loader.hpp"
#include "runtime.hpp"
#include "wisp/source.hpp"

namespace {

void BM_SimCorridorScenario(benchmark::State& state) {
  wisp::PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  double robot_s = 0;
  size_t frames = 0, samples = 0;
  for (auto _ : state) {
    auto root = wisp::load_run_config(std::string(WISP_SOURCE_DIR) + "/config/sim_corridor.yaml", {});
    wisp::ConfigNode& section = root->find("sources")->items[0];
    const wisp::FoundPlugin& p = loader.find("sim", wisp::PluginKind::kSource);
    p.descriptor->schema().validate(section, "sources[0] (sim)", {"type", "name", "inputs"});
    auto sim = loader.create<wisp::Source>(p, wisp::Config(root, &section, "sources[0]", 1));
    frames = samples = 0;
    while (auto s = sim->next()) {
      ++samples;
      frames += s->as<wisp::RgbdFrame>() != nullptr;
      robot_s = s->t;
    }
  }
  state.counters["robot_s"] = robot_s;
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_SimCorridorScenario)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
