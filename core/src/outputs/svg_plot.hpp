#pragma once
// A small SVG plotter for run outputs and `wisp compare`: line series, markers, horizontal
// reference lines, axes with "nice" ticks (1, 2, 5 × 10^k), a legend and an optional log-scale
// y axis. Every coordinate is printed with fixed precision, so the same data always gives the
// same bytes.
#include <string>
#include <vector>

namespace wisp::svg {

enum class MarkerShape { kCircle, kCross, kSquare, kTriangle };

struct LineStyle {
  std::string colour;   ///< CSS colour; empty takes the next palette colour
  double width = 1.5;   ///< stroke width, pixels
  bool dashed = false;
};

struct MarkerStyle {
  std::string colour;   ///< CSS colour; empty takes the next palette colour
  MarkerShape shape = MarkerShape::kCircle;
  double size = 4;      ///< half-width of the marker, pixels
  /// False: the markers do not widen the axes (landmarks far from a trajectory must not shrink
  /// it to a corner); those outside the view are left out and the legend says how many.
  bool sets_extent = true;
};

/// One thing drawn on a Plot (what add_line, add_markers and add_hline record).
struct PlotSeries {
  enum class Kind { kLine, kMarkers, kHline, kColouredLine } kind = Kind::kLine;
  std::string label;  ///< legend text; empty keeps the series out of the legend
  std::vector<double> x, y;  ///< kHline: y holds the one value, x is empty
  std::vector<double> values;  ///< kColouredLine: the value that colours each point
  std::vector<std::string> point_labels;  ///< kMarkers: empty, or one per point
  LineStyle line;
  MarkerStyle marker;
};

struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 640;            ///< plot area width in pixels (margins and legend come on top)
  int height = 480;           ///< plot area height in pixels (equal_aspect: at most)
  bool equal_aspect = false;  ///< one data unit as long on x as on y (maps, trajectories)
  bool y_from_zero = false;   ///< non-negative data: the y axis starts at 0 (linear axes only)
  bool log_y = false;         ///< log10 y axis; values <= log_floor are drawn at log_floor
  double log_floor = 1e-12;   ///< only with log_y: the clamp for zero and negative values
};

class Plot {
 public:
  explicit Plot(PlotOptions options);

  /// A polyline through (x[i], y[i]); a NaN coordinate breaks it into separate pieces.
  /// An empty label keeps the series out of the legend.
  void add_line(const std::string& label, const std::vector<double>& x,
                const std::vector<double>& y, LineStyle style = {});
  /// One marker per point; `point_labels` (empty, or one per point) are written beside them.
  void add_markers(const std::string& label, const std::vector<double>& x,
                   const std::vector<double>& y, MarkerStyle style = {},
                   const std::vector<std::string>& point_labels = {});
  /// A polyline coloured point by point by `values` (e.g. the error along a trajectory) on a
  /// perceptually uniform scale from min to max, with a colour bar titled `value_label`. One
  /// coloured line a plot.
  void add_coloured_line(const std::string& label, const std::vector<double>& x,
                         const std::vector<double>& y, const std::vector<double>& values,
                         const std::string& value_label, double width = 2.0);
  /// A horizontal line across the plot at y (e.g. an rmse). It counts for the y range.
  void add_hline(const std::string& label, double y, LineStyle style = {});
  /// A shaded vertical band from x_from to x_to under the series (e.g. a hard stretch of a
  /// run), `label` written at its top. It does not count for the axes' ranges.
  void add_band(const std::string& label, double x_from, double x_to, const std::string& colour = "#bbbbbb");

  /// True when no series has a drawable point.
  bool empty() const;
  /// The complete SVG document (starts with "<svg"). An empty plot renders as no_data_svg.
  std::string render() const;

 private:
  std::string next_colour();

  PlotOptions options_;
  std::vector<PlotSeries> series_;
  struct Band {
    std::string label, colour;
    double from = 0, to = 0;
  };
  std::vector<Band> bands_;
  size_t colours_used_ = 0;
  std::string colour_bar_label_;
};

/// The colour of `fraction` (clamped to [0, 1]) on the coloured lines' scale (viridis-like:
/// dark blue, teal, green, yellow), as "#rrggbb".
std::string scale_colour(double fraction);

/// A small SVG that says "no data" under `title`, for a plot whose data the run lacked.
std::string no_data_svg(const std::string& title);

/// Colour `index` of a fixed, colour-blind friendly palette (cycles).
std::string palette_colour(size_t index);

/// A tick step of 1, 2 or 5 × 10^k giving about `target_count` intervals over `range` (> 0):
/// range / target_count rounded to the nearest such value.
double nice_step(double range, int target_count);
/// The multiples of nice_step(hi - lo, target_count) within [lo, hi] (computed as k·step, so
/// no rounding drift accumulates).
std::vector<double> nice_ticks(double lo, double hi, int target_count = 6);

/// Escapes &, <, >, " and ' for SVG text and attribute values.
std::string xml_escape(const std::string& text);

}  // namespace wisp::svg
