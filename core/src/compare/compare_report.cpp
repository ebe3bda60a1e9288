// compare.md / compare.html / compare.json / overlaid SVG plots of a `wisp compare` grid. Everything but the
// timing columns is a function of the runs' outputs, so a comparison is reproducible.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "compare/compare.hpp"
#include "outputs/json_text.hpp"
#include "compare/compare_results.hpp"
#include "outputs/atomic_file.hpp"
#include "outputs/report_document.hpp"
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
  write_file_atomically((fs::path(spec.output_dir) / "compare.json").string(), json_text(j) + "\n");

  // compare.md / compare.html: the paper's layout, mean ± std over seeds, and the ratio to the
  // first variant.
  ReportDocument doc("wisp compare: " + fs::path(spec.file).filename().string());
  {
    std::ostringstream intro;
    intro << "Base config `" << spec.base_config << "`, " << spec.seeds.size() << " seed(s) [";
    for (size_t i = 0; i < spec.seeds.size(); ++i) intro << (i ? ", " : "") << spec.seeds[i];
    intro << "], every variant on identical input.";
    doc.paragraph(intro.str());
  }
  if (!missing.empty()) {
    doc.paragraph("**INCOMPLETE: " + std::to_string(missing.size()) + " of " +
                  std::to_string(all.size()) +
                  " runs missing**; the figures below are over the runs that finished. Rerun a "
                  "missing task, then `wisp compare --collect " + spec.output_dir + "`.");
    std::vector<std::vector<std::string>> rows;
    for (const auto* r : missing)
      rows.push_back({spec.variants[r->task.variant].name, std::to_string(r->task.seed),
                      std::to_string(r->task.index), r->missing, r->log.empty() ? "-" : r->log});
    doc.table({"variant", "seed", "task", "why", "log"}, rows);
  }
  doc.heading(2, "Trajectory error (ATE, metres, mean ± std over seeds)");
  {
    std::vector<std::vector<std::string>> rows;
    for (size_t v = 0; v < nv; ++v) {
      std::vector<std::string> row{spec.variants[v].name};
      for (Field f : {&RunFigures::rmse, &RunFigures::median, &RunFigures::std, &RunFigures::min,
                      &RunFigures::max}) {
        const MeanStd m = stats_of(v, f);
        row.push_back(fmt(m.mean) + " ± " + fmt(m.std));
      }
      row.push_back(fmt(stats_of(v, &RunFigures::rmse).mean / ref_rmse.mean, 3));
      rows.push_back(row);
    }
    doc.table({"variant", "RMSE", "median", "std", "min", "max", "RMSE / " + spec.variants[0].name},
              rows);
  }
  doc.heading(2, "Map and time");
  {
    std::vector<std::vector<std::string>> rows;
    for (size_t v = 0; v < nv; ++v) {
      const MeanStd lm = stats_of(v, &RunFigures::landmark_rmse);
      rows.push_back({spec.variants[v].name, fmt(lm.mean) + " ± " + fmt(lm.std),
                      fmt(stats_of(v, &RunFigures::step_ms).mean, 4),
                      fmt(stats_of(v, &RunFigures::runtime_s).mean, 2)});
    }
    doc.table({"variant", "landmark RMSE after alignment [m]", "step median [ms]", "runtime [s]"},
              rows);
  }
  doc.paragraph("Variants:");
  {
    std::vector<std::string> items;
    for (const auto& v : spec.variants) {
      std::string item = "**" + v.name + "**:";
      if (v.overrides.empty()) item += " the base config";
      for (const auto& o : v.overrides) item += " `--set " + o + "`";
      items.push_back(item);
    }
    doc.list(items);
  }
  doc.paragraph("Plots (first seed): [trajectories](trajectories.svg), [error over time](error.svg), "
                "[error CDF, all seeds](error_cdf.svg). Timing columns are wall-clock and vary run "
                "to run; everything else is reproducible.");
  doc.plot("trajectories.svg", "trajectories, first seed, aligned");
  doc.plot("error.svg", "ATE over time, first seed");
  doc.plot("error_cdf.svg", "error CDF, all seeds");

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
  const std::map<std::string, std::string> svgs{
      {"trajectories.svg", traj.render()}, {"error.svg", err.render()}, {"error_cdf.svg", cdf.render()}};
  for (const auto& [name, svg] : svgs)
    write_file_atomically((fs::path(spec.output_dir) / name).string(), svg);
  // Last: the reports appear once what they show exists.
  write_file_atomically((fs::path(spec.output_dir) / "compare.html").string(), render_html(doc, svgs));
  write_file_atomically((fs::path(spec.output_dir) / "compare.md").string(), render_markdown(doc));
  return missing.empty();
}

}  // namespace wisp
