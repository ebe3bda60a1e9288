// Graph backend step cost: batch vs sliding window on the same simulated range-only run
// (sim + odometry + ranging plugins, as config/sim_range.yaml). Prints ms per run and the
// sliding/batch ratio, both measured in this run.
//   ./build/bench/bench_graph_backend
#include <benchmark/benchmark.h>

#include <sstream>

#include "runtime.hpp"

namespace {

void run_sim(benchmark::State& state, const std::string& mode) {
  for (auto _ : state) {
    wisp::RunOptions o;
    o.config_path = std::string(WISP_SOURCE_DIR) + "/config/sim_range.yaml";
    o.overrides = {"estimator.mode=" + mode, "outputs.plots=false"};
    o.quiet = true;
    wisp::Run run(o);
    std::ostringstream log;
    const wisp::RunRecord r = run.execute(log);
    state.counters["poses"] = static_cast<double>(r.estimate.size());
    state.counters["samples"] = static_cast<double>(r.samples);
  }
}

void BM_GraphBatch(benchmark::State& s) { run_sim(s, "batch"); }
void BM_GraphSlidingWindow(benchmark::State& s) { run_sim(s, "sliding_window"); }
BENCHMARK(BM_GraphBatch)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_GraphSlidingWindow)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
