#include "outputs/svg_plot.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "outputs/number_format.hpp"

namespace wisp::svg {
namespace {

using Kind = PlotSeries::Kind;

// Layout, pixels. The legend column is added right of the plot area so it never hides data.
constexpr double kMarginLeft = 72, kMarginRight = 16, kMarginBottom = 48;
constexpr double kTitleHeight = 32, kNoTitleTop = 12;
constexpr double kCharWidth = 7;       // rough width of a 12 px sans-serif character
constexpr double kLegendRow = 18, kLegendSample = 26;
constexpr double kTickSpacingPx = 80;  // about one tick this many pixels apart

std::string px(double value) { return format_fixed(value, 2); }

struct Interval {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void include(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  double span() const { return hi - lo; }
};

struct Axis {
  double lo = 0, hi = 1;  // in axis units (log10 of the data on a log axis)
  std::vector<double> ticks;
  bool log = false;
  int decimals = 0;  // of linear tick labels
};

// Where the plot area sits on the canvas and how data maps onto it.
struct Frame {
  Axis x, y;
  double left = 0, top = 0, width = 0, height = 0;
  bool log_y = false;
  double log_floor = 0;

  // Data y to axis units: in log mode log10(max(y, floor)), so zeros stay drawable.
  double axis_y(double y) const {
    return log_y && !std::isnan(y) ? std::log10(std::max(y, log_floor)) : y;
  }
  double sx(double x) const { return left + (x - this->x.lo) / (this->x.hi - this->x.lo) * width; }
  double sy_axis(double v) const {
    return top + height - (v - this->y.lo) / (this->y.hi - this->y.lo) * height;
  }
  double sy(double y) const { return sy_axis(axis_y(y)); }
  bool drawable(double x, double y) const { return std::isfinite(x) && std::isfinite(axis_y(y)); }
};

int decimals_for_step(double step) {
  if (step >= 1) return 0;
  return static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
}

// k·step for every integer k with k·step in [lo, hi] (no accumulated rounding drift).
std::vector<double> multiples_within(double lo, double hi, double step) {
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1)
    ticks.push_back(k == 0 ? 0.0 : k * step);
  return ticks;
}

// Pads an interval by 4 % a side; a degenerate one (one point, a constant) gets a usable width.
Interval padded(Interval r) {
  const double pad = r.span() > 0 ? 0.04 * r.span() : (r.lo == 0 ? 1.0 : 0.1 * std::abs(r.lo));
  return {r.lo - pad, r.hi + pad};
}

// The interval as given (already padded); ticks at the multiples of `step` inside it.
Axis linear_axis(Interval r, double step) {
  Axis axis;
  axis.lo = r.lo;
  axis.hi = r.hi;
  axis.decimals = decimals_for_step(step);
  axis.ticks = multiples_within(axis.lo, axis.hi, step);
  return axis;
}

// Whole decades, at most about eight labelled. `r` is already in log10 units.
Axis log_axis(Interval r) {
  Axis axis;
  axis.log = true;
  axis.lo = std::floor(r.lo);
  axis.hi = std::ceil(r.hi);
  if (axis.hi <= axis.lo) axis.hi = axis.lo + 1;
  const double every = std::max(1.0, std::ceil((axis.hi - axis.lo) / 8));
  axis.ticks = multiples_within(axis.lo, axis.hi, every);
  return axis;
}

// Stretches both intervals to the same data units per pixel, around their centres.
void equalise(Interval& x, Interval& y, double width, double height) {
  const double per_px = std::max(x.span() / width, y.span() / height);
  const double cx = 0.5 * (x.lo + x.hi), cy = 0.5 * (y.lo + y.hi);
  x = {cx - 0.5 * per_px * width, cx + 0.5 * per_px * width};
  y = {cy - 0.5 * per_px * height, cy + 0.5 * per_px * height};
}

// Same scale on both axes and one tick step for both, so grid cells are square.
// A wide map gets a shorter plot (down to a third of the width) instead of empty bands.
void equal_aspect_axes(Interval xr, Interval yr, Frame& f) {
  Interval x = padded(xr), y = padded(yr);
  const double fitted = std::round(f.width * y.span() / x.span());
  f.height = std::clamp(fitted, std::min(f.height, std::round(f.width / 3)), f.height);
  equalise(x, y, f.width, f.height);
  const double longest = std::max(f.width, f.height);
  const double step = nice_step(x.span() / f.width * longest,
                                static_cast<int>(longest / kTickSpacingPx));
  f.x = linear_axis(x, step);
  f.y = linear_axis(y, step);
}

void choose_axes(const std::vector<PlotSeries>& series, const PlotOptions& o, Frame& f) {
  Interval xr, yr;
  for (const PlotSeries& s : series) {
    if (s.kind == Kind::kHline) {
      yr.include(f.axis_y(s.y[0]));
      continue;
    }
    if (s.kind == Kind::kMarkers && !s.marker.sets_extent) continue;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!f.drawable(s.x[i], s.y[i])) continue;
      xr.include(s.x[i]);
      yr.include(f.axis_y(s.y[i]));
    }
  }
  if (o.equal_aspect) return equal_aspect_axes(xr, yr, f);
  const Interval x = padded(xr);
  Interval y = padded(yr);
  // Non-negative data (errors, say) starts at the zero line rather than below it.
  if (o.y_from_zero && !f.log_y && yr.lo >= 0) y.lo = 0;
  f.x = linear_axis(x, nice_step(x.span(), static_cast<int>(f.width / kTickSpacingPx)));
  f.y = f.log_y ? log_axis(yr)
                : linear_axis(y, nice_step(y.span(), static_cast<int>(f.height / kTickSpacingPx)));
}

std::string tick_label(const Axis& axis, double tick) {
  if (!axis.log) return format_fixed(tick, axis.decimals);
  const int decade = static_cast<int>(std::lround(tick));
  if (decade >= -3 && decade <= 4) return format_fixed(std::pow(10.0, decade), std::max(0, -decade));
  return "1e" + std::to_string(decade);
}

const char* dash_attribute(const LineStyle& style) {
  return style.dashed ? " stroke-dasharray=\"6 4\"" : "";
}

std::string marker_element(MarkerShape shape, double x, double y, double s,
                           const std::string& colour) {
  std::ostringstream out;
  switch (shape) {
    case MarkerShape::kCircle:
      out << "<circle cx=\"" << px(x) << "\" cy=\"" << px(y) << "\" r=\"" << px(s)
          << "\" fill=\"" << colour << "\" fill-opacity=\"0.8\"/>";
      break;
    case MarkerShape::kSquare:
      out << "<rect x=\"" << px(x - s) << "\" y=\"" << px(y - s) << "\" width=\"" << px(2 * s)
          << "\" height=\"" << px(2 * s) << "\" fill=\"" << colour << "\"/>";
      break;
    case MarkerShape::kCross:
      out << "<path d=\"M" << px(x - s) << "," << px(y - s) << " L" << px(x + s) << ","
          << px(y + s) << " M" << px(x - s) << "," << px(y + s) << " L" << px(x + s) << ","
          << px(y - s) << "\" stroke=\"" << colour << "\" stroke-width=\"2\" fill=\"none\"/>";
      break;
    case MarkerShape::kTriangle:
      out << "<path d=\"M" << px(x) << "," << px(y - s) << " L" << px(x + s) << ","
          << px(y + s) << " L" << px(x - s) << "," << px(y + s) << " Z\" fill=\"" << colour
          << "\"/>";
      break;
  }
  return out.str();
}

void draw_axes(const Frame& f, const PlotOptions& o, std::ostream& out) {
  const double bottom = f.top + f.height, right = f.left + f.width;
  out << "<g class=\"grid\" stroke=\"#dddddd\" stroke-width=\"1\">\n";
  for (double t : f.x.ticks)
    out << "<line x1=\"" << px(f.sx(t)) << "\" y1=\"" << px(f.top) << "\" x2=\"" << px(f.sx(t))
        << "\" y2=\"" << px(bottom) << "\"/>\n";
  for (double t : f.y.ticks)
    out << "<line x1=\"" << px(f.left) << "\" y1=\"" << px(f.sy_axis(t)) << "\" x2=\""
        << px(right) << "\" y2=\"" << px(f.sy_axis(t)) << "\"/>\n";
  out << "</g>\n";
  out << "<rect x=\"" << px(f.left) << "\" y=\"" << px(f.top) << "\" width=\"" << px(f.width)
      << "\" height=\"" << px(f.height) << "\" fill=\"none\" stroke=\"#333333\"/>\n";
  out << "<g class=\"tick-labels\" fill=\"#333333\">\n";
  for (double t : f.x.ticks)
    out << "<text x=\"" << px(f.sx(t)) << "\" y=\"" << px(bottom + 16)
        << "\" text-anchor=\"middle\">" << xml_escape(tick_label(f.x, t)) << "</text>\n";
  for (double t : f.y.ticks)
    out << "<text x=\"" << px(f.left - 6) << "\" y=\"" << px(f.sy_axis(t) + 4)
        << "\" text-anchor=\"end\">" << xml_escape(tick_label(f.y, t)) << "</text>\n";
  out << "</g>\n";
  if (!o.x_label.empty())
    out << "<text x=\"" << px(f.left + f.width / 2) << "\" y=\"" << px(bottom + 38)
        << "\" text-anchor=\"middle\">" << xml_escape(o.x_label) << "</text>\n";
  if (!o.y_label.empty()) {
    const std::string mid = px(f.top + f.height / 2);
    out << "<text x=\"16\" y=\"" << mid << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 "
        << mid << ")\">" << xml_escape(o.y_label) << "</text>\n";
  }
}

void draw_hline(const Frame& f, const PlotSeries& s, std::ostream& out) {
  const std::string y = px(f.sy(s.y[0]));
  out << "<line x1=\"" << px(f.left) << "\" y1=\"" << y << "\" x2=\"" << px(f.left + f.width)
      << "\" y2=\"" << y << "\" stroke=\"" << s.line.colour << "\" stroke-width=\""
      << px(s.line.width) << "\"" << dash_attribute(s.line) << "/>\n";
}

void draw_polyline(const PlotSeries& s, const std::vector<std::pair<double, double>>& piece,
                   std::ostream& out) {
  if (piece.empty()) return;
  out << "<polyline fill=\"none\" stroke=\"" << s.line.colour << "\" stroke-width=\""
      << px(s.line.width) << "\" stroke-linejoin=\"round\"" << dash_attribute(s.line)
      << " points=\"";
  for (size_t i = 0; i < piece.size(); ++i)
    out << (i ? " " : "") << px(piece[i].first) << "," << px(piece[i].second);
  out << "\"/>\n";
}

// One polyline per NaN-free piece. A point within half a pixel of the previously kept one adds
// nothing visible and is dropped (a piece's last point is always kept), which keeps the files
// of long runs small.
void draw_line(const Frame& f, const PlotSeries& s, std::ostream& out) {
  std::vector<std::pair<double, double>> piece;
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (!f.drawable(s.x[i], s.y[i])) {
      draw_polyline(s, piece, out);
      piece.clear();
      continue;
    }
    const std::pair<double, double> p{f.sx(s.x[i]), f.sy(s.y[i])};
    const bool last = i + 1 == s.x.size() || !f.drawable(s.x[i + 1], s.y[i + 1]);
    const bool too_close = !piece.empty() && std::abs(p.first - piece.back().first) < 0.5 &&
                           std::abs(p.second - piece.back().second) < 0.5;
    if (too_close && !last) continue;
    piece.push_back(p);
  }
  draw_polyline(s, piece, out);
}

bool inside(const Frame& f, double x, double y) {
  return x >= f.left && x <= f.left + f.width && y >= f.top && y <= f.top + f.height;
}

size_t markers_outside(const Frame& f, const PlotSeries& s) {
  size_t n = 0;
  for (size_t i = 0; i < s.x.size(); ++i)
    if (f.drawable(s.x[i], s.y[i]) && !inside(f, f.sx(s.x[i]), f.sy(s.y[i]))) ++n;
  return n;
}

void draw_markers(const Frame& f, const PlotSeries& s, std::ostream& out) {
  out << "<g class=\"markers\">\n";
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (!f.drawable(s.x[i], s.y[i])) continue;
    const double x = f.sx(s.x[i]), y = f.sy(s.y[i]), r = s.marker.size;
    if (!inside(f, x, y)) continue;
    out << marker_element(s.marker.shape, x, y, r, s.marker.colour) << "\n";
    if (!s.point_labels.empty() && !s.point_labels[i].empty())
      out << "<text x=\"" << px(x + r + 2) << "\" y=\"" << px(y - r - 2)
          << "\" font-size=\"10\" fill=\"" << s.marker.colour << "\">"
          << xml_escape(s.point_labels[i]) << "</text>\n";
  }
  out << "</g>\n";
}

constexpr int kColourSteps = 16;  // distinct colours of a coloured line (keeps files small)

Interval value_range(const PlotSeries& s) {
  Interval r;
  for (double v : s.values) r.include(v);
  return r;
}

int colour_step(double v, const Interval& r) {
  if (!(r.span() > 0)) return 0;
  return std::clamp(static_cast<int>((v - r.lo) / r.span() * kColourSteps), 0, kColourSteps - 1);
}

// Runs of points in one colour step become one polyline; neighbouring runs share their end
// point so the line stays continuous.
void draw_coloured_line(const Frame& f, const PlotSeries& s, std::ostream& out) {
  const Interval r = value_range(s);
  PlotSeries run = s;
  std::vector<std::pair<double, double>> piece;
  int step = -1;
  auto flush = [&] {
    if (piece.size() >= 2) {
      run.line.colour = scale_colour((step + 0.5) / kColourSteps);
      draw_polyline(run, piece, out);
    }
  };
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (!f.drawable(s.x[i], s.y[i]) || !std::isfinite(s.values[i])) {
      flush();
      piece.clear();
      step = -1;
      continue;
    }
    const std::pair<double, double> p{f.sx(s.x[i]), f.sy(s.y[i])};
    const int this_step = colour_step(s.values[i], r);
    if (step >= 0 && this_step != step) {
      piece.push_back(p);
      flush();
      piece = {piece.back()};
    } else if (!piece.empty() && std::abs(p.first - piece.back().first) < 0.5 &&
               std::abs(p.second - piece.back().second) < 0.5 && i + 1 < s.x.size()) {
      continue;
    } else {
      piece.push_back(p);
    }
    step = this_step;
  }
  flush();
}

void draw_colour_bar(const PlotSeries& s, const std::string& title, double x, double y,
                     double height, std::ostream& out) {
  const Interval r = value_range(s);
  if (!std::isfinite(r.lo)) return;
  out << "<g class=\"colour-bar\">\n<text x=\"" << px(x) << "\" y=\"" << px(y) << "\">"
      << xml_escape(title) << "</text>\n";
  const double top = y + 8, step_h = height / kColourSteps;
  for (int k = 0; k < kColourSteps; ++k)  // highest value on top
    out << "<rect x=\"" << px(x) << "\" y=\"" << px(top + (kColourSteps - 1 - k) * step_h)
        << "\" width=\"14\" height=\"" << px(step_h + 0.5) << "\" fill=\""
        << scale_colour((k + 0.5) / kColourSteps) << "\"/>\n";
  const int decimals = decimals_for_step(nice_step(std::max(r.span(), 1e-12), 4)) + 1;
  out << "<text x=\"" << px(x + 20) << "\" y=\"" << px(top + 10) << "\">"
      << format_fixed(r.hi, decimals) << "</text>\n<text x=\"" << px(x + 20) << "\" y=\""
      << px(top + height) << "\">" << format_fixed(r.lo, decimals) << "</text>\n</g>\n";
}

void draw_legend(const Frame& f, const std::vector<PlotSeries>& series, double x, double y,
                 std::ostream& out) {
  out << "<g class=\"legend\">\n";
  for (const PlotSeries& s : series) {
    if (s.label.empty()) continue;
    std::string label = s.label;
    if (s.kind == Kind::kMarkers && !s.marker.sets_extent) {
      const size_t outside = markers_outside(f, s);
      if (outside) label += " (" + std::to_string(outside) + " outside the view)";
    }
    if (s.kind == Kind::kMarkers)
      out << marker_element(s.marker.shape, x + kLegendSample / 2, y, s.marker.size,
                            s.marker.colour)
          << "\n";
    else
      out << "<line x1=\"" << px(x) << "\" y1=\"" << px(y) << "\" x2=\"" << px(x + kLegendSample)
          << "\" y2=\"" << px(y) << "\" stroke=\""
          << (s.kind == Kind::kColouredLine ? scale_colour(0.5) : s.line.colour)
          << "\" stroke-width=\"" << px(std::max(2.0, s.line.width)) << "\""
          << dash_attribute(s.line) << "/>\n";
    out << "<text x=\"" << px(x + kLegendSample + 6) << "\" y=\"" << px(y + 4) << "\">"
        << xml_escape(label) << "</text>\n";
    y += kLegendRow;
  }
  out << "</g>\n";
}

}  // namespace

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string scale_colour(double fraction) {
  // Five stops of matplotlib's viridis, linearly interpolated.
  static const std::array<std::array<double, 3>, 5> kStops = {{{68, 1, 84},
                                                              {59, 82, 139},
                                                              {33, 145, 140},
                                                              {94, 201, 98},
                                                              {253, 231, 37}}};
  const double f = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0) * 4;
  const size_t i = std::min<size_t>(3, static_cast<size_t>(f));
  const double w = f - i;
  char text[8];
  int rgb[3];
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<int>(std::lround(kStops[i][c] * (1 - w) + kStops[i + 1][c] * w));
  std::snprintf(text, sizeof text, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return text;
}

std::string palette_colour(size_t index) {
  // Okabe–Ito, ordered so the first two (estimate vs truth, say) contrast strongly.
  static const std::array<const char*, 8> kPalette = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                      "#E69F00", "#56B4E9", "#000000", "#F0E442"};
  return kPalette[index % kPalette.size()];
}

double nice_step(double range, int target_count) {
  if (!(range > 0) || !std::isfinite(range)) return 1.0;
  const double raw = range / std::max(1, target_count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  // Rounded to the nearest nice value, so the count lands near the target either way.
  const double nice = fraction < 1.5 ? 1 : fraction < 3 ? 2 : fraction < 7 ? 5 : 10;
  return nice * magnitude;
}

std::vector<double> nice_ticks(double lo, double hi, int target_count) {
  if (!(hi > lo)) return {};
  return multiples_within(lo, hi, nice_step(hi - lo, target_count));
}

std::string no_data_svg(const std::string& title) {
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"320\" height=\"120\" "
         "viewBox=\"0 0 320 120\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"320\" height=\"120\" fill=\"white\" stroke=\"#cccccc\"/>\n"
      << "<text x=\"160\" y=\"40\" text-anchor=\"middle\" font-size=\"14\">" << xml_escape(title)
      << "</text>\n"
      << "<text x=\"160\" y=\"75\" text-anchor=\"middle\" fill=\"#777777\">no data</text>\n"
      << "</svg>\n";
  return out.str();
}

Plot::Plot(PlotOptions options) : options_(std::move(options)) {}

namespace {

// A series of `kind` with the first points of x and y: as many as the shorter has, at most n.
PlotSeries points_series(Kind kind, const std::string& label, const std::vector<double>& x,
                         const std::vector<double>& y, size_t n) {
  PlotSeries s;
  s.kind = kind;
  s.label = label;
  n = std::min({n, x.size(), y.size()});
  s.x.assign(x.begin(), x.begin() + n);
  s.y.assign(y.begin(), y.begin() + n);
  return s;
}

}  // namespace

std::string Plot::next_colour() { return palette_colour(colours_used_++); }

void Plot::add_line(const std::string& label, const std::vector<double>& x,
                    const std::vector<double>& y, LineStyle style) {
  PlotSeries s = points_series(Kind::kLine, label, x, y, x.size());
  s.line = std::move(style);
  if (s.line.colour.empty()) s.line.colour = next_colour();
  series_.push_back(std::move(s));
}

void Plot::add_markers(const std::string& label, const std::vector<double>& x,
                       const std::vector<double>& y, MarkerStyle style,
                       const std::vector<std::string>& point_labels) {
  PlotSeries s = points_series(Kind::kMarkers, label, x, y, x.size());
  if (!point_labels.empty()) {
    s.point_labels = point_labels;
    s.point_labels.resize(s.x.size());
  }
  s.marker = std::move(style);
  if (s.marker.colour.empty()) s.marker.colour = next_colour();
  series_.push_back(std::move(s));
}

void Plot::add_coloured_line(const std::string& label, const std::vector<double>& x,
                             const std::vector<double>& y, const std::vector<double>& values,
                             const std::string& value_label, double width) {
  PlotSeries s = points_series(Kind::kColouredLine, label, x, y, values.size());
  s.values.assign(values.begin(), values.begin() + s.x.size());
  s.line.width = width;
  colour_bar_label_ = value_label;
  series_.push_back(std::move(s));
}

void Plot::add_hline(const std::string& label, double y, LineStyle style) {
  PlotSeries s;
  s.kind = Kind::kHline;
  s.label = label;
  s.y = {y};
  s.line = std::move(style);
  if (s.line.colour.empty()) s.line.colour = next_colour();
  series_.push_back(std::move(s));
}

void Plot::add_band(const std::string& label, double x_from, double x_to, const std::string& colour) {
  if (std::isfinite(x_from) && std::isfinite(x_to) && x_to > x_from)
    bands_.push_back({label, colour, x_from, x_to});
}

bool Plot::empty() const {
  for (const PlotSeries& s : series_) {
    if (s.kind == Kind::kHline) continue;  // a reference line alone is not data
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) return false;
  }
  return true;
}

std::string Plot::render() const {
  if (empty()) return no_data_svg(options_.title);
  Frame f;
  f.left = kMarginLeft;
  f.top = options_.title.empty() ? kNoTitleTop : kTitleHeight;
  f.width = options_.width;
  f.height = options_.height;
  f.log_y = options_.log_y;
  f.log_floor = options_.log_floor;
  choose_axes(series_, options_, f);

  size_t longest_label = 0, legend_rows = 0;
  for (const PlotSeries& s : series_) {
    longest_label = std::max(longest_label, s.label.size());
    legend_rows += s.label.empty() ? 0 : 1;
  }
  const PlotSeries* coloured = nullptr;
  bool unbounded_markers = false;
  for (const PlotSeries& s : series_) {
    if (s.kind == Kind::kColouredLine) coloured = &s;
    if (s.kind == Kind::kMarkers && !s.marker.sets_extent) unbounded_markers = true;
  }
  // Room for "(N outside the view)" after a label, and for the colour bar's title.
  const size_t longest = std::max(longest_label + (unbounded_markers ? 22 : 0),
                                  coloured ? colour_bar_label_.size() : 0);
  const double legend_width = legend_rows ? kLegendSample + 14 + kCharWidth * longest : 0;
  const double legend_bottom = f.top + 10 + kLegendRow * static_cast<double>(legend_rows);
  const double bar_height = 160;
  const double total_w = f.left + f.width + kMarginRight + legend_width;
  const double total_h = std::max(f.top + f.height + kMarginBottom,
                                  legend_bottom + (coloured ? bar_height + 40 : 0));

  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << px(total_w) << "\" height=\""
      << px(total_h) << "\" viewBox=\"0 0 " << px(total_w) << " " << px(total_h)
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  out << "<rect width=\"" << px(total_w) << "\" height=\"" << px(total_h)
      << "\" fill=\"white\"/>\n";
  if (!options_.title.empty())
    out << "<text x=\"" << px(f.left + f.width / 2) << "\" y=\"20\" text-anchor=\"middle\" "
        << "font-size=\"14\">" << xml_escape(options_.title) << "</text>\n";
  draw_axes(f, options_, out);
  for (const Band& b : bands_) {
    const double x0 = std::max(f.sx(b.from), f.left), x1 = std::min(f.sx(b.to), f.left + f.width);
    if (!(x1 > x0)) continue;
    out << "<rect x=\"" << px(x0) << "\" y=\"" << px(f.top) << "\" width=\"" << px(x1 - x0)
        << "\" height=\"" << px(f.height) << "\" fill=\"" << b.colour << "\" fill-opacity=\"0.25\"/>\n";
    if (!b.label.empty())
      out << "<text x=\"" << px((x0 + x1) / 2) << "\" y=\"" << px(f.top + 12)
          << "\" text-anchor=\"middle\" font-size=\"10\">" << xml_escape(b.label) << "</text>\n";
  }
  for (const PlotSeries& s : series_) {  // in the order added: later series on top
    if (s.kind == Kind::kHline) draw_hline(f, s, out);
    if (s.kind == Kind::kLine) draw_line(f, s, out);
    if (s.kind == Kind::kColouredLine) draw_coloured_line(f, s, out);
    if (s.kind == Kind::kMarkers) draw_markers(f, s, out);
  }
  if (legend_rows) draw_legend(f, series_, f.left + f.width + kMarginRight, f.top + 10, out);
  if (coloured)
    draw_colour_bar(*coloured, colour_bar_label_, f.left + f.width + kMarginRight,
                    legend_bottom + 12, bar_height, out);
  out << "</svg>\n";
  return out.str();
}

}  // namespace wisp::svg
