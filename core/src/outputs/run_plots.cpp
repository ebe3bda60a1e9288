#include "outputs/run_plots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "outputs/svg_plot.hpp"

namespace wisp {
namespace {

// Landmark id labels only when they stay readable.
constexpr size_t kMaxLabelledLandmarks = 25;
constexpr const char* kTruthColour = "#555555";

struct XY {
  std::vector<double> x, y;
  void add(const Eigen::Vector3d& p) {
    x.push_back(p.x());
    y.push_back(p.y());
  }
};

XY plane(const Trajectory& trajectory, const Similarity3* alignment) {
  XY xy;
  for (const StampedPose& p : trajectory) xy.add(alignment ? alignment->apply(p.pose).t : p.pose.t);
  return xy;
}

// Plots of a run share one time origin: its earliest time stamp of any kind.
double start_time(const RunRecord& record) {
  double t0 = std::numeric_limits<double>::infinity();
  for (const Trajectory* t : {&record.estimate, &record.online, &record.groundtruth})
    for (const StampedPose& p : *t) t0 = std::min(t0, p.t);
  for (const auto& entry : record.health)
    for (const HealthReport& h : entry.second) t0 = std::min(t0, h.t);
  for (const auto& entry : record.estimator_eigenvalues) t0 = std::min(t0, entry.first);
  return std::isfinite(t0) ? t0 : 0.0;
}

void add_landmarks(svg::Plot& plot, const RunRecord& record, const RunEvaluation& e) {
  XY truth;
  std::vector<std::string> truth_ids;
  for (const LandmarkEstimate& l : record.groundtruth_landmarks) {
    truth.add(l.position);
    truth_ids.push_back(l.id);
  }
  XY estimated;
  std::vector<std::string> ids;
  for (const LandmarkComparison& row : e.landmarks) {
    estimated.add(row.aligned_position);
    ids.push_back(row.estimate.id);
  }
  // Label the estimates when there are some, else the truth; only when few enough to read.
  if (!ids.empty()) truth_ids.clear();
  if (ids.size() > kMaxLabelledLandmarks) ids.clear();
  if (truth_ids.size() > kMaxLabelledLandmarks) truth_ids.clear();
  if (!truth.x.empty())
    plot.add_markers("landmarks (truth)", truth.x, truth.y,
                     {kTruthColour, svg::MarkerShape::kCross, 5}, truth_ids);
  if (!estimated.x.empty())
    plot.add_markers("landmarks (estimate)", estimated.x, estimated.y,
                     {svg::palette_colour(4), svg::MarkerShape::kCircle, 4}, ids);
}

struct Series {
  std::string label;
  std::vector<double> t, value;
};

std::vector<Series> eigen_series(const RunRecord& record, double t0) {
  std::vector<Series> all;
  for (const auto& [instance, reports] : record.health) {
    Series s{instance, {}, {}};
    for (const HealthReport& h : reports) {
      if (!std::isfinite(h.min_eigenvalue)) continue;
      s.t.push_back(h.t - t0);
      s.value.push_back(h.min_eigenvalue);
    }
    if (!s.t.empty()) all.push_back(std::move(s));
  }
  std::string estimator = "estimator";
  for (const PluginInstanceInfo& p : record.plugins)
    if (p.kind == PluginKind::kEstimator) {
      estimator += " (" + p.instance + ")";
      break;
    }
  Series s{estimator, {}, {}};
  for (const auto& [t, value] : record.estimator_eigenvalues) {
    if (!std::isfinite(value)) continue;
    s.t.push_back(t - t0);
    s.value.push_back(value);
  }
  if (!s.t.empty()) all.push_back(std::move(s));
  return all;
}

// The sources' marked stretches (e.g. the simulator's dark corridor) as shaded bands.
void mark_spans(const RunRecord& record, double t0, svg::Plot& plot) {
  for (const MarkedSpan& s : record.marked_spans) plot.add_band(s.label, s.from_s - t0, s.to_s - t0);
}

// Log scale when the positive values span more than two decades or some value is <= 0 (a
// collapsed eigenvalue next to healthy ones); the floor sits two decades below the smallest
// positive value so a collapse shows as a drop to the bottom.
void choose_y_scale(const std::vector<Series>& all, svg::PlotOptions& options) {
  double min_positive = std::numeric_limits<double>::infinity(), max_value = -min_positive;
  bool non_positive = false;
  for (const Series& s : all)
    for (double v : s.value) {
      max_value = std::max(max_value, v);
      if (v > 0) min_positive = std::min(min_positive, v);
      else non_positive = true;
    }
  if (!(max_value > 0)) return;  // nothing positive: a log axis could show nothing
  if (max_value / min_positive > 100 || non_positive) {
    options.log_y = true;
    options.log_floor = min_positive * 1e-2;
  }
}

}  // namespace

std::string trajectory_svg(const RunRecord& record, const RunEvaluation& e) {
  svg::PlotOptions options;
  options.title = "Trajectory (x-y)";
  options.x_label = "x [m]";
  options.y_label = "y [m]";
  options.height = 640;
  options.equal_aspect = true;
  svg::Plot plot(options);
  const Similarity3* alignment = e.has_ate ? &e.ate.alignment : nullptr;
  if (!record.groundtruth.empty()) {
    const XY truth = plane(record.groundtruth, nullptr);
    plot.add_line("ground truth", truth.x, truth.y, {kTruthColour, 2.0, false});
  }
  const std::string suffix =
      alignment ? std::string(" (aligned: ") + to_string(record.ate_options.alignment) + ")" : "";
  if (!record.online.empty()) {
    const XY online = plane(record.online, alignment);
    plot.add_line("online estimate" + suffix, online.x, online.y,
                  {svg::palette_colour(2), 1.0, true});
  }
  const XY estimate = plane(record.estimate, alignment);
  if (!estimate.x.empty())
    plot.add_line("estimate" + suffix, estimate.x, estimate.y, {svg::palette_colour(0), 1.5, false});
  add_landmarks(plot, record, e);
  if (!estimate.x.empty())
    plot.add_markers("start", {estimate.x.front()}, {estimate.y.front()},
                     {svg::palette_colour(2), svg::MarkerShape::kTriangle, 6});
  return plot.render();
}

std::string error_svg(const RunRecord& record, const RunEvaluation& e) {
  svg::PlotOptions options;
  options.title = "Absolute trajectory error";
  options.x_label = "time since start [s]";
  options.y_label = "error [m]";
  options.height = 360;
  options.y_from_zero = true;
  svg::Plot plot(options);
  if (!e.has_ate) return plot.render();
  const double t0 = start_time(record);
  std::vector<double> t;
  for (double time : e.ate.times) t.push_back(time - t0);
  mark_spans(record, t0, plot);
  plot.add_line("translation error", t, e.ate.errors, {svg::palette_colour(0), 1.5, false});
  plot.add_hline("rmse", e.ate.stats.rmse, {svg::palette_colour(1), 1.0, true});
  return plot.render();
}

std::string eigen_svg(const RunRecord& record) {
  const std::vector<Series> all = eigen_series(record, start_time(record));
  svg::PlotOptions options;
  options.title = "Smallest eigenvalue (degeneracy)";
  options.x_label = "time since start [s]";
  options.y_label = "min eigenvalue";
  options.height = 360;
  choose_y_scale(all, options);
  if (options.log_y) options.y_label += " (log scale)";
  svg::Plot plot(options);
  mark_spans(record, start_time(record), plot);
  for (const Series& s : all) plot.add_line(s.label, s.t, s.value);
  return plot.render();
}

}  // namespace wisp
