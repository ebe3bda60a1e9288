// compare.md / compare.json / overlaid SVG plots of a `wisp compare` grid. Everything but the
// timing columns is a function of the runs' outputs, so a comparison is reproducible.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "compare/compare.hpp"
#include "compare/compare_results.hpp"
#include "outputs/atomic_file.hpp"
#include "outputs/svg_plot.hpp"

namespace wisp {
namespace fs = std::filesystem;
namespace {

struct MeanStd {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();
  size_t n = 0;
};

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd r;
  std::vector<double> finite;
  for (double x : v)
    if (std::isfinite(x)) finite.push_back(x);
  r.n = finite.size();
  if (finite.empty()) return r;
  double s = 0;
  for (double x : finite) s += x;
  r.mean = s / finite.size();
  double ss = 0;
  for (double x : finite) ss += (x - r.mean) * (x - r.mean);
  r.std = std::sqrt(ss / finite.size());
  return r;
}

using RunFigures = CompareFigures;

std::string fmt(double v, int precision = 4) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(precision) << v;
  return o.str();
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

bool write_compare_report(const CompareSpec& spec) {
  fs::create_directories(spec.output_dir);
  const std::vector<CompareRunResult> all = collect_compare_runs(spec);
  std::vector<const CompareRunResult*> runs, missing;
  for (const auto& r : all) (r.complete ? runs : missing).push_back(&r);
  const size_t nv = spec.variants.size();
  std::vector<std::vector<RunFigures>> per_variant(nv);
  for (const auto* r : runs) per_variant[r->task.variant].push_back(r->figures);

  using Field = double RunFigures::*;
  const std::vector<std::pair<std::string, Field>> fields{
      {"ate_rmse_m", &RunFigures::rmse},       {"ate_median_m", &RunFigures::median},
      {"ate_std_m", &RunFigures::std},         {"ate_min_m", &RunFigures::min},
      {"ate_max_m", &RunFigures::max},         {"landmark_rmse_m", &RunFigures::landmark_rmse},
      {"step_ms_median", &RunFigures::step_ms}, {"runtime_s", &RunFigures::runtime_s}};
  auto stats_of = [&](size_t v, Field f) {
    std::vector<double> values;
    for (const auto& fig : per_variant[v]) values.push_back(fig.*f);
    return mean_std(values);
  };

  // compare.json
  nlohmann::json j;
  j["compare_file"] = spec.file;
  j["base"] = spec.base_config;
  j["seeds"] = spec.seeds;
  j["complete"] = missing.empty();
  j["missing_runs"] = nlohmann::json::array();
  for (const auto* r : missing)
    j["missing_runs"].push_back({{"variant", spec.variants[r->task.variant].name},
                                 {"seed", r->task.seed},
                                 {"task", r->task.index},
                                 {"folder", r->task.run.output_dir},
                                 {"reason", r->missing},
                                 {"log", r->log.empty() ? nlohmann::json() : nlohmann::json(r->log)}});
  j["variants"] = nlohmann::json::array();
  const MeanStd ref_rmse = stats_of(0, &RunFigures::rmse);
  for (size_t v = 0; v < nv; ++v) {
    nlohmann::json jv;
    jv["name"] = spec.variants[v].name;
    jv["overrides"] = spec.variants[v].overrides;
    for (const auto& [name, f] : fields) {
      const MeanStd m = stats_of(v, f);
      jv["mean"][name] = num(m.mean);
      jv["std"][name] = num(m.std);
    }
    const MeanStd rmse = stats_of(v, &RunFigures::rmse);
    jv["rmse_ratio_to_first"] = num(rmse.mean / ref_rmse.mean);
    jv["runs"] = nlohmann::json::array();
    size_t k = 0;
    for (const auto* r : runs) {
      if (r->task.variant != v) continue;
      const RunFigures& fig = per_variant[v][k++];
      nlohmann::json jr{{"seed", r->task.seed}};
      for (const auto& [name, f] : fields) jr[name] = num(fig.*f);
      jv["runs"].push_back(jr);
    }
    j["variants"].push_back(jv);
  }
  write_file_atomically((fs::path(spec.output_dir) / "compare.json").string(), j.dump(2) + "\n");

  // compare.md: the paper's layout, mean ± std over seeds, and the ratio to the first variant.
  std::ostringstream md;
  md << "# wisp compare: " << fs::path(spec.file).filename().string() << "\n\n"
     << "Base config `" << spec.base_config << "`, " << spec.seeds.size() << " seed(s) [";
  for (size_t i = 0; i < spec.seeds.size(); ++i) md << (i ? ", " : "") << spec.seeds[i];
  md << "], every variant on identical input.\n\n";
  if (!missing.empty()) {
    md << "**INCOMPLETE: " << missing.size() << " of " << all.size()
       << " runs missing**; the figures below are over the runs that finished. Rerun a "
          "missing task, then `wisp compare --collect "
       << spec.output_dir << "`.\n\n| variant | seed | task | why | log |\n|---|---|---|---|---|\n";
    for (const auto* r : missing)
      md << "| " << spec.variants[r->task.variant].name << " | " << r->task.seed << " | "
         << r->task.index << " | " << r->missing << " | " << (r->log.empty() ? "-" : r->log)
         << " |\n";
    md << "\n";
  }
  md << "## Trajectory error (ATE, metres, mean ± std "
        "over seeds)\n\n| variant | RMSE | median | std | min | max | RMSE / "
     << spec.variants[0].name << " |\n|---|---|---|---|---|---|---|\n";
  for (size_t v = 0; v < nv; ++v) {
    md << "| " << spec.variants[v].name;
    for (Field f : {&RunFigures::rmse, &RunFigures::median, &RunFigures::std, &RunFigures::min,
                    &RunFigures::max}) {
      const MeanStd m = stats_of(v, f);
      md << " | " << fmt(m.mean) << " ± " << fmt(m.std);
    }
    md << " | " << fmt(stats_of(v, &RunFigures::rmse).mean / ref_rmse.mean, 3) << " |\n";
  }
  md << "\n## Map and time\n\n| variant | landmark RMSE after alignment [m] | step median [ms] "
        "| runtime [s] |\n|---|---|---|---|\n";
  for (size_t v = 0; v < nv; ++v) {
    const MeanStd lm = stats_of(v, &RunFigures::landmark_rmse);
    md << "| " << spec.variants[v].name << " | " << fmt(lm.mean) << " ± " << fmt(lm.std) << " | "
       << fmt(stats_of(v, &RunFigures::step_ms).mean, 4) << " | "
       << fmt(stats_of(v, &RunFigures::runtime_s).mean, 2) << " |\n";
  }
  md << "\nVariants:\n\n";
  for (const auto& v : spec.variants) {
    md << "- **" << v.name << "**:";
    if (v.overrides.empty()) md << " the base config";
    for (const auto& o : v.overrides) md << " `--set " << o << "`";
    md << "\n";
  }
  md << "\nPlots (first seed): [trajectories](trajectories.svg), [error over time](error.svg), "
        "[error CDF, all seeds](error_cdf.svg). Timing columns are wall-clock and vary run to "
        "run; everything else is reproducible.\n";
  write_file_atomically((fs::path(spec.output_dir) / "compare.md").string(), md.str());

  // Overlaid plots.
  svg::PlotOptions traj_opts{"Trajectories (first seed, aligned)", "x [m]", "y [m]"};
  traj_opts.equal_aspect = true;
  svg::Plot traj(traj_opts);
  svg::PlotOptions err_opts{"ATE over time (first seed)", "time [s]", "error [m]"};
  err_opts.y_from_zero = true;
  svg::Plot err(err_opts);
  svg::PlotOptions cdf_opts{"Error CDF (all seeds)", "error [m]", "fraction of poses"};
  cdf_opts.y_from_zero = true;
  svg::Plot cdf(cdf_opts);
  bool truth_drawn = false;
  for (size_t v = 0; v < nv; ++v) {
    const CompareRunResult* first = nullptr;
    std::vector<double> all_errors;
    for (const auto* r : runs)
      if (r->task.variant == v && !r->errors.empty()) {
        if (!first) first = r;
        all_errors.insert(all_errors.end(), r->errors.begin(), r->errors.end());
      }
    if (!first) continue;
    if (!truth_drawn) {
      std::vector<double> x, y;
      for (const auto& p : first->reference) {
        x.push_back(p.x());
        y.push_back(p.y());
      }
      traj.add_line("ground truth", x, y, {"#444444", 1.5, false});
      truth_drawn = true;
    }
    std::vector<double> x, y, t;
    for (const auto& p : first->aligned_estimate) {
      x.push_back(p.x());
      y.push_back(p.y());
    }
    const std::string colour = svg::palette_colour(v);
    traj.add_line(spec.variants[v].name, x, y, {colour, 1.5, false});
    const double t0 = first->times.front();
    for (double ti : first->times) t.push_back(ti - t0);
    err.add_line(spec.variants[v].name, t, first->errors, {colour, 1.2, false});
    std::sort(all_errors.begin(), all_errors.end());
    std::vector<double> frac(all_errors.size());
    for (size_t i = 0; i < all_errors.size(); ++i)
      frac[i] = static_cast<double>(i + 1) / all_errors.size();
    cdf.add_line(spec.variants[v].name, all_errors, frac, {colour, 1.5, false});
  }
  write_file_atomically((fs::path(spec.output_dir) / "trajectories.svg").string(), traj.render());
  write_file_atomically((fs::path(spec.output_dir) / "error.svg").string(), err.render());
  write_file_atomically((fs::path(spec.output_dir) / "error_cdf.svg").string(), cdf.render());
  return missing.empty();
}

}  // namespace wisp
