#include "outputs/run_plots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "outputs/number_format.hpp"
#include "outputs/svg_plot.hpp"

namespace wisp {
namespace {

// Landmark id labels only when they stay readable.
constexpr size_t kMaxLabelledLandmarks = 25;
constexpr const char* kTruthColour = "#555555";

struct XY {
  PlotPlane plane = PlotPlane::kXY;
  std::vector<double> x, y;
  void add(const Eigen::Vector3d& p) {
    x.push_back(p.x());
    y.push_back(plane == PlotPlane::kXY ? p.y() : p.z());
  }
};

XY project(const Trajectory& trajectory, const Similarity3* alignment, PlotPlane plane) {
  XY xy{plane, {}, {}};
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

void add_landmarks(svg::Plot& plot, const RunRecord& record, const RunEvaluation& e,
                   PlotPlane plane) {
  XY truth{plane, {}, {}};
  std::vector<std::string> truth_ids;
  for (const LandmarkEstimate& l : record.groundtruth_landmarks) {
    truth.add(l.position);
    truth_ids.push_back(l.id);
  }
  XY estimated{plane, {}, {}};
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
                     {kTruthColour, svg::MarkerShape::kCross, 5, false}, truth_ids);
  if (!estimated.x.empty())
    plot.add_markers("landmarks (estimate)", estimated.x, estimated.y,
                     {svg::palette_colour(4), svg::MarkerShape::kCircle, 4, false}, ids);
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

// Bins of about two pixels of a 640-pixel-wide plot: each becomes its median (the line) and
// its minimum (the envelope), so per-step oscillation does not paint a solid band.
constexpr int kEigenBins = 320;

struct Decimated {
  std::vector<double> t, median, min;
};

Decimated decimate(const Series& s, double t_lo, double t_hi) {
  Decimated d;
  if (s.t.size() <= 2 * static_cast<size_t>(kEigenBins) || !(t_hi > t_lo)) {
    d.t = s.t;
    d.median = s.value;
    d.min = s.value;
    return d;
  }
  const double width = (t_hi - t_lo) / kEigenBins;
  size_t i = 0;
  for (int b = 0; b < kEigenBins && i < s.t.size(); ++b) {
    const double end = b + 1 == kEigenBins ? std::numeric_limits<double>::infinity()
                                           : t_lo + (b + 1) * width;
    std::vector<double> bin;
    for (; i < s.t.size() && s.t[i] < end; ++i) bin.push_back(s.value[i]);
    if (bin.empty()) {  // a gap in the reports breaks the line
      d.t.push_back(t_lo + (b + 0.5) * width);
      d.median.push_back(std::numeric_limits<double>::quiet_NaN());
      d.min.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    std::sort(bin.begin(), bin.end());
    const size_t n = bin.size();
    d.t.push_back(t_lo + (b + 0.5) * width);
    d.median.push_back(n % 2 ? bin[n / 2] : 0.5 * (bin[n / 2 - 1] + bin[n / 2]));
    d.min.push_back(bin.front());
  }
  return d;
}

// The stretches (from, to) the primary sensor's eigenvalue spent below the threshold.
std::vector<std::pair<double, double>> below_threshold(const Series& s, double threshold) {
  std::vector<std::pair<double, double>> spans;
  for (size_t i = 0; i < s.t.size(); ++i) {
    if (!(s.value[i] < threshold)) continue;
    const double from = s.t[i];
    while (i + 1 < s.t.size() && s.value[i + 1] < threshold) ++i;
    const double to = i + 1 < s.t.size() ? s.t[i + 1] : s.t[i];
    spans.emplace_back(from, to);
  }
  return spans;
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

bool has_vertical_motion(const RunRecord& record) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Trajectory* t : {&record.estimate, &record.groundtruth})
    for (const StampedPose& p : *t) {
      lo = std::min(lo, p.pose.t.z());
      hi = std::max(hi, p.pose.t.z());
    }
  return hi > lo;
}

std::string trajectory_svg(const RunRecord& record, const RunEvaluation& e, PlotPlane plane) {
  svg::PlotOptions options;
  const bool xy = plane == PlotPlane::kXY;
  options.title = xy ? "Trajectory (x-y)" : "Trajectory, side view (x-z)";
  options.x_label = "x [m]";
  options.y_label = xy ? "y [m]" : "z [m]";
  options.height = 640;
  options.equal_aspect = true;
  svg::Plot plot(options);
  const Similarity3* alignment = e.has_ate ? &e.ate.alignment : nullptr;
  if (!record.groundtruth.empty()) {
    const XY truth = project(record.groundtruth, nullptr, plane);
    plot.add_line("ground truth", truth.x, truth.y, {kTruthColour, 2.0, false});
  }
  const std::string suffix =
      alignment ? std::string(" (aligned: ") + to_string(record.ate_options.alignment) + ")" : "";
  if (!record.online.empty()) {
    const XY online = project(record.online, alignment, plane);
    plot.add_line("online estimate" + suffix, online.x, online.y,
                  {svg::palette_colour(2), 1.0, true});
  }
  const XY estimate = project(record.estimate, alignment, plane);
  if (e.has_ate && !e.ate.aligned_estimate.empty()) {
    // The matched poses carry an error each: the estimate is drawn coloured by it, over a thin
    // line of every pose (unmatched stretches stay visible).
    plot.add_line("", estimate.x, estimate.y, {svg::palette_colour(0), 0.8, false});
    const XY matched = project(e.ate.aligned_estimate, nullptr, plane);
    plot.add_coloured_line("estimate" + suffix + ", coloured by error", matched.x, matched.y,
                           e.ate.errors, "ATE error [m]");
  } else if (!estimate.x.empty()) {
    plot.add_line("estimate" + suffix, estimate.x, estimate.y, {svg::palette_colour(0), 1.5, false});
  }
  add_landmarks(plot, record, e, plane);
  if (!estimate.x.empty())
    plot.add_markers("start", {estimate.x.front()}, {estimate.y.front()},
                     {svg::palette_colour(2), svg::MarkerShape::kTriangle, 6});
  return plot.render();
}

namespace {

// One error series over time since the run's start, its rmse as a dashed line and the sources'
// marked stretches shaded; "no data" when `times` is empty.
std::string over_time_svg(const RunRecord& record, const std::string& title,
                          const std::string& y_label, const std::string& series,
                          const std::vector<double>& times, const std::vector<double>& values,
                          double rmse, const std::string& unit) {
  svg::PlotOptions options;
  options.title = title;
  options.x_label = "time since start [s]";
  options.y_label = y_label;
  options.height = 360;
  options.y_from_zero = true;
  svg::Plot plot(options);
  if (times.empty()) return plot.render();
  const double t0 = start_time(record);
  std::vector<double> t;
  for (double time : times) t.push_back(time - t0);
  mark_spans(record, t0, plot);
  plot.add_line(series, t, values, {svg::palette_colour(0), 1.5, false});
  plot.add_hline("rmse " + format_general(rmse, 3) + " " + unit, rmse,
                 {svg::palette_colour(1), 1.0, true});
  return plot.render();
}

}  // namespace

std::string error_svg(const RunRecord& record, const RunEvaluation& e) {
  static const std::vector<double> none;
  return over_time_svg(record, "Absolute trajectory error, translation", "error [m]",
                       "translation error", e.has_ate ? e.ate.times : none, e.ate.errors,
                       e.ate.stats.rmse, "m");
}

std::string rotation_error_svg(const RunRecord& record, const RunEvaluation& e) {
  std::vector<double> times, angle;
  double sum_sq = 0;
  if (e.has_ate)
    for (size_t i = 0; i < e.ate.times.size(); ++i) {
      const Eigen::Quaterniond& qr = e.ate.reference[i].pose.q;
      const Eigen::Quaterniond& qe = e.ate.aligned_estimate[i].pose.q;
      const double a = Eigen::AngleAxisd(qr.conjugate() * qe).angle() * 180.0 / M_PI;
      times.push_back(e.ate.times[i]);
      angle.push_back(a);
      sum_sq += a * a;
    }
  const double rmse = std::sqrt(sum_sq / std::max<size_t>(1, angle.size()));
  return over_time_svg(record, "Absolute trajectory error, rotation", "rotation error [deg]",
                       "rotation error", times, angle, rmse, "deg");
}

std::string rpe_svg(const RunRecord& record, const RunEvaluation& e) {
  const char* unit = record.rpe_options.unit == DeltaUnit::kFrames   ? " frame(s)"
                     : record.rpe_options.unit == DeltaUnit::kMetres ? " m"
                                                                     : " s";
  static const std::vector<double> none;
  return over_time_svg(record,
                       "Relative pose error, translation (delta " +
                           format_general(record.rpe_options.delta, 6) + unit + ")",
                       "error [m]", "translation error", e.has_rpe ? e.rpe.times : none,
                       e.rpe.errors, e.rpe.stats.rmse, "m");
}

std::string eigen_svg(const RunRecord& record) {
  const double t0 = start_time(record);
  const std::vector<Series> all = eigen_series(record, t0);
  svg::PlotOptions options;
  options.title = "Smallest eigenvalue of JᵀJ (degeneracy)";
  options.x_label = "time since start [s]";
  options.y_label = "smallest eigenvalue [information units]";
  options.height = 360;
  choose_y_scale(all, options);
  if (options.log_y) options.y_label += ", log scale";
  svg::Plot plot(options);
  mark_spans(record, t0, plot);
  double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo;
  for (const Series& s : all)
    if (!s.t.empty()) {
      t_lo = std::min(t_lo, s.t.front());
      t_hi = std::max(t_hi, s.t.back());
    }
  const bool gated = std::isfinite(record.fusion_threshold);
  if (gated)
    for (const Series& s : all)
      if (s.label == record.fusion_primary)
        for (const auto& [from, to] : below_threshold(s, record.fusion_threshold))
          plot.add_band("", from, to, "#E69F00");
  size_t k = 0;
  for (const Series& s : all) {
    const Decimated d = decimate(s, t_lo, t_hi);
    const std::string colour = svg::palette_colour(k++);
    const bool binned = d.t.size() != s.t.size();
    plot.add_line(s.label + (binned ? " (median per bin)" : ""), d.t, d.median, {colour, 1.5, false});
    if (binned) plot.add_line(s.label + " (minimum per bin)", d.t, d.min, {colour, 0.8, true});
  }
  if (gated)
    plot.add_hline("fusion.threshold " + format_general(record.fusion_threshold, 4) + " (" +
                       record.fusion_primary + " below it: shaded, WiFi fixes pass)",
                   record.fusion_threshold, {"#D55E00", 1.2, true});
  return plot.render();
}

}  // namespace wisp
