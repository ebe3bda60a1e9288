// PDR alone on real walks (ILC site1 F2 by default): every walk read by the ilc source on its
// own, its IMU samples through the pdr plugin as a run uses it, the steps integrated, and the
// result scored at the walk's waypoints (as recorded) after an SE(2) fit per walk; the Sim(2)
// fit's scale says how far the stride is off. Variants show the gain of each piece against a
// plain baseline (fixed stride, raw rotation-vector yaw). Then the plugin's time per IMU
// sample (Google Benchmark; ratio to the source's own time per sample, measured alike).
//   ./build/bench/bench_pdr_ilc [--floor DIR] [--set key=value ...] [--json FILE]
//                               [--table-only] [--plot FILE.svg] [--per-walk]
//                               [benchmark flags]
// --per-walk lists every walk (pdr defaults): waypoints, SE(2)-aligned ATE, Sim(2) scale.
// --plot draws the walk of median error (pdr defaults): the SE(2)-aligned PDR path over the
// waypoints.
// --json writes the table as {"<variant>": {"walks_scored": N, "walks_eligible": N,
// "median_m": …, "mean_m": …, "p90_m": …, "max_m": …, "scale_median": …}}.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "loader.hpp"
#include "outputs/svg_plot.hpp"
#include "wisp/evaluation.hpp"
#include "wisp/sensor.hpp"
#include "wisp/source.hpp"

namespace {

using namespace wisp;
namespace fs = std::filesystem;

PluginLoader& loader() {
  static PluginLoader l({WISP_BUILD_PLUGIN_DIR});
  return l;
}

template <typename T>
PluginHandle<T> make(const std::string& name, PluginKind kind, const std::string& yaml,
                     const std::string& section) {
  const FoundPlugin& p = loader().find(name, kind);
  ConfigNode n = parse_config_string(yaml, "bench.yaml");
  p.descriptor->schema().validate(n, section);
  auto root = std::make_shared<ConfigNode>(n);
  return loader().create<T>(p, Config(root, root.get(), section, 1));
}

// The samples of walk `index` of the `count` in `folder` (the others excluded), waypoints on
// `waypoint`.
std::vector<Sample> walk_samples(const std::string& folder, size_t index, size_t count) {
  std::string exclude;
  for (size_t i = 0; i < count; ++i)
    if (i != index) exclude += (exclude.empty() ? "" : ", ") + std::to_string(i);
  auto src = make<Source>("ilc", PluginKind::kSource,
                          "path: " + folder + "\ntest_walks: [" + std::to_string(index) +
                              "]\nexclude: [" + exclude + "]\nwaypoint_stream: true\n",
                          "sources[0]");
  std::vector<Sample> out;
  while (auto s = src->next()) out.push_back(std::move(*s));
  return out;
}

struct WalkResult {
  size_t waypoints = 0;
  bool scored = false;
  double ate = 0, scale = 1;
  Trajectory truth, aligned_path;  ///< the waypoints, and the whole PDR path after the SE(2) fit
};

// Runs the pdr sensor over one walk and scores its integrated path at the waypoints.
WalkResult score_walk(const std::vector<Sample>& samples, const std::string& pdr_yaml) {
  auto pdr = make<Sensor>("pdr", PluginKind::kSensor, pdr_yaml + "\ncut_streams: [waypoint]\n",
                          "sensors[0]");
  NoEstimator est;
  Trajectory truth, path;
  Pose3 pose;
  bool started = false;
  for (const Sample& s : samples) {
    if (s.stream == "waypoint") truth.push_back({s.t, s.as<GroundTruthSample>()->pose});
    if (!pdr->accepts(s)) continue;
    SensorOutput out;
    pdr->process(s, est, out);
    for (const Measurement& m : out.measurements)
      if (const auto* r = std::get_if<RelativePose>(&m)) {
        if (!started) path.push_back({r->t_from, pose});
        started = true;
        pose = pose.compose(r->delta);
        path.push_back({r->t_to, pose});
      }
  }
  WalkResult w;
  w.waypoints = truth.size();
  if (truth.size() < 3 || path.size() < 2) return w;
  AteOptions o;
  o.max_time_diff_s = 1e-3;
  o.alignment = Alignment::kSE2;
  try {
    const AteResult se2 = compute_ate(truth, path, o);
    w.ate = se2.stats.rmse;
    w.truth = truth;
    for (const StampedPose& p : path) w.aligned_path.push_back({p.t, se2.alignment.apply(p.pose)});
    o.alignment = Alignment::kSim2;
    w.scale = compute_ate(truth, path, o).alignment.scale;
    w.scored = true;
  } catch (const std::exception&) {
  }
  return w;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double i = q * double(v.size() - 1);
  const size_t lo = size_t(i);
  return lo + 1 < v.size() ? v[lo] + (i - double(lo)) * (v[lo + 1] - v[lo]) : v[lo];
}

using Keys = std::map<std::string, std::string>;  // dotted key -> YAML value

// Nested block YAML of dotted keys: {a.b: 1, a.c: 2} -> "a:\n  b: 1\n  c: 2\n".
std::string to_yaml(const Keys& keys) {
  std::string out;
  std::vector<std::string> open;  // the current chain of parent maps
  for (const auto& [key, value] : keys) {
    std::vector<std::string> parts;
    size_t from = 0, dot;
    while ((dot = key.find('.', from)) != std::string::npos) {
      parts.push_back(key.substr(from, dot - from));
      from = dot + 1;
    }
    size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common])
      ++common;
    open.resize(common);
    for (size_t i = common; i < parts.size(); ++i) {
      out += std::string(2 * i, ' ') + parts[i] + ":\n";
      open.push_back(parts[i]);
    }
    out += std::string(2 * parts.size(), ' ') + key.substr(from) + ": " + value + "\n";
  }
  return out;
}

struct Variant {
  const char* name;
  Keys keys;
};

std::string g_floor = std::string(WISP_DATA_DIR) + "/wifi/ilc-site1-F2/path_data_files";
Keys g_sets;  // --set key=value, over every variant
std::vector<std::vector<Sample>> g_walks;

std::string g_plot;  // --plot FILE
bool g_per_walk = false;

// The SE(2)-aligned PDR path of one walk over its waypoints.
void plot_walk(const WalkResult& w, size_t index, const std::string& path) {
  svg::PlotOptions o;
  o.title = "PDR vs truth, walk " + std::to_string(index) + " (SE(2)-aligned ATE " +
            std::to_string(w.ate).substr(0, 4) + " m at the waypoints)";
  o.x_label = "x [m] (east)";
  o.y_label = "y [m] (north)";
  o.equal_aspect = true;
  svg::Plot plot(o);
  std::vector<double> px, py, tx, ty;
  for (const auto& p : w.aligned_path) {
    px.push_back(p.pose.t.x());
    py.push_back(p.pose.t.y());
  }
  std::vector<std::string> labels;
  for (size_t i = 0; i < w.truth.size(); ++i) {
    tx.push_back(w.truth[i].pose.t.x());
    ty.push_back(w.truth[i].pose.t.y());
    labels.push_back(std::to_string(i));
  }
  plot.add_line("waypoints joined (not the walked path)", tx, ty, {"#888888", 1.0, true});
  plot.add_markers("waypoints (truth)", tx, ty, {"#000000", svg::MarkerShape::kSquare, 4}, labels);
  plot.add_line("PDR (pdr defaults)", px, py, {"#d62728", 1.5, false});
  std::ofstream(path) << plot.render();
}

nlohmann::json print_table() {
  nlohmann::json json;
  std::string per_walk;
  const std::vector<Variant> variants = {
      {"baseline: fixed 0.7 m stride, raw rotation-vector yaw",
       {{"stride.model", "fixed"}, {"heading.gyro_time_constant_s", "0"}}},
      {"+ Weinberg stride", {{"heading.gyro_time_constant_s", "0"}}},
      {"+ gyroscope between rotation vectors (pdr defaults)", {}},
  };
  std::printf("PDR alone, %zu walks of %s; SE(2)-aligned ATE at the waypoints, per walk\n\n",
              g_walks.size(), g_floor.c_str());
  std::printf("| variant | walks scored | median [m] | mean [m] | p90 [m] | max [m] | "
              "Sim(2) scale median | scale p10-p90 |\n|---|---|---|---|---|---|---|---|\n");
  for (const Variant& v : variants) {
    std::vector<double> ate, scale;
    std::vector<std::pair<double, size_t>> by_error;
    size_t eligible = 0;
    for (size_t i = 0; i < g_walks.size(); ++i) {
      Keys keys = v.keys;
      for (const auto& [k, value] : g_sets) keys[k] = value;
      const WalkResult r = score_walk(g_walks[i], to_yaml(keys));
      if (r.waypoints >= 3) ++eligible;
      if (!r.scored) continue;
      ate.push_back(r.ate);
      scale.push_back(r.scale);
      by_error.emplace_back(r.ate, i);
      if (g_per_walk && &v == &variants.back())
        per_walk += "| " + std::to_string(i) + " | " + std::to_string(r.waypoints) + " | " +
                    std::to_string(r.ate).substr(0, 5) + " | " + std::to_string(r.scale).substr(0, 5) +
                    " |\n";
    }
    if (!g_plot.empty() && &v == &variants.back() && !by_error.empty()) {
      std::sort(by_error.begin(), by_error.end());
      const size_t median_walk = by_error[by_error.size() / 2].second;
      Keys keys = v.keys;
      for (const auto& [k, value] : g_sets) keys[k] = value;
      plot_walk(score_walk(g_walks[median_walk], to_yaml(keys)), median_walk, g_plot);
    }
    double mean = 0;
    for (double e : ate) mean += e / double(ate.size());
    json[v.name] = {{"walks_scored", ate.size()},       {"walks_eligible", eligible},
                    {"median_m", quantile(ate, 0.5)},   {"mean_m", mean},
                    {"p90_m", quantile(ate, 0.9)},      {"max_m", quantile(ate, 1.0)},
                    {"scale_median", quantile(scale, 0.5)}};
    std::printf("| %s | %zu of %zu | %.2f | %.2f | %.2f | %.2f | %.3f | %.3f-%.3f |\n", v.name,
                ate.size(), eligible, quantile(ate, 0.5), mean, quantile(ate, 0.9),
                quantile(ate, 1.0), quantile(scale, 0.5), quantile(scale, 0.1),
                quantile(scale, 0.9));
  }
  std::printf("\n(walks with >= 3 waypoints are scored; the scale is what a free-scale fit "
              "would multiply the PDR path by)\n\n");
  if (g_per_walk)
    std::printf("| walk | waypoints | SE(2)-aligned ATE [m] | Sim(2) scale |\n|---|---|---|---|\n%s\n",
                per_walk.c_str());
  return json;
}

// The longest walk's samples, for timing.
const std::vector<Sample>& timing_walk() {
  static const std::vector<Sample>* w = [] {
    const std::vector<Sample>* best = &g_walks.front();
    for (const auto& x : g_walks)
      if (x.size() > best->size()) best = &x;
    return best;
  }();
  return *w;
}

void BM_PdrPerImuSample(benchmark::State& state) {
  const auto& walk = timing_walk();
  NoEstimator est;
  size_t n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto pdr = make<Sensor>("pdr", PluginKind::kSensor, "cut_streams: [wifi]\n", "sensors[0]");
    state.ResumeTiming();
    for (const Sample& s : walk) {
      if (!pdr->accepts(s)) continue;
      SensorOutput out;
      pdr->process(s, est, out);
      benchmark::DoNotOptimize(out);
      n += s.as<ImuSample>() != nullptr;
    }
  }
  state.counters["per_imu_sample"] =
      benchmark::Counter(double(n), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PdrPerImuSample)->Unit(benchmark::kMillisecond);

// The baseline of the ratio: reading the same walk's file through the ilc source.
void BM_ReadWalkThroughSource(benchmark::State& state) {
  const auto& walk = timing_walk();
  size_t index = 0;
  for (size_t i = 0; i < g_walks.size(); ++i)
    if (&g_walks[i] == &walk) index = i;
  for (auto _ : state) benchmark::DoNotOptimize(walk_samples(g_floor, index, g_walks.size()));
}
BENCHMARK(BM_ReadWalkThroughSource)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest{argv[0]};
  std::string json_path;
  bool table_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json" && i + 1 < argc) {
      json_path = argv[++i];
    } else if (a == "--plot" && i + 1 < argc) {
      g_plot = argv[++i];
    } else if (a == "--per-walk") {
      g_per_walk = true;
    } else if (a == "--table-only") {
      table_only = true;
    } else if (a == "--floor" && i + 1 < argc) {
      g_floor = argv[++i];
    } else if (a == "--set" && i + 1 < argc) {
      std::string kv = argv[++i];
      const size_t eq = kv.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "bench_pdr_ilc: --set expects key=value, found '%s'\n", kv.c_str());
        return 2;
      }
      g_sets[kv.substr(0, eq)] = kv.substr(eq + 1);
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (!fs::is_directory(g_floor)) {
    std::printf("bench_pdr_ilc: %s is absent: nothing to measure\n", g_floor.c_str());
    return 0;
  }
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(g_floor)) n += e.path().extension() == ".txt";
  for (size_t i = 0; i < n; ++i) g_walks.push_back(walk_samples(g_floor, i, n));
  const nlohmann::json table = print_table();
  if (!json_path.empty()) {
    const std::string partial = json_path + ".partial";
    std::ofstream(partial) << table.dump(2) << "\n";
    fs::rename(partial, json_path);
  }
  if (table_only) return 0;
  int rest_argc = int(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
