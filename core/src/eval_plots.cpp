#include "eval_plots.hpp"

#include <filesystem>
#include <system_error>

#include "outputs/atomic_file.hpp"
#include "outputs/number_format.hpp"
#include "outputs/svg_plot.hpp"
#include "wisp/error.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

std::string over_time(const std::string& title, const std::vector<double>& times,
                      const std::vector<double>& errors, double rmse, const std::string& unit) {
  svg::PlotOptions o{title, "time since start [s]", "error [" + unit + "]"};
  o.height = 360;
  o.y_from_zero = true;
  svg::Plot plot(o);
  std::vector<double> t;
  const double t0 = times.empty() ? 0 : times.front();
  for (double x : times) t.push_back(x - t0);
  plot.add_line("error", t, errors, {svg::palette_colour(0), 1.5, false});
  plot.add_hline("rmse " + format_general(rmse, 4) + " " + unit, rmse,
                 {svg::palette_colour(1), 1.0, true});
  return plot.render();
}

}  // namespace

std::vector<std::string> write_eval_plots(const std::string& dir, const Trajectory& reference,
                                          const AteResult& ate, const std::optional<RpeResult>& rpe,
                                          PoseRelation relation, Alignment alignment) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir))
    throw Error("cannot create --save_plot folder " + dir + ": " +
                    (error ? error.message() : "a file of that name exists"),
                kExitFailure);
  const std::string unit = unit_of(relation);
  std::vector<std::string> files;
  auto save = [&](const std::string& name, const std::string& svg) {
    const std::string path = (fs::path(dir) / name).string();
    write_file_atomically(path, svg);
    files.push_back(path);
  };

  svg::PlotOptions o{std::string("Trajectory (x-y), estimate aligned: ") + to_string(alignment),
                     "x [m]", "y [m]"};
  o.height = 640;
  o.equal_aspect = true;
  svg::Plot trajectory(o);
  std::vector<double> x, y;
  for (const StampedPose& p : reference) {
    x.push_back(p.pose.t.x());
    y.push_back(p.pose.t.y());
  }
  trajectory.add_line("reference", x, y, {"#555555", 2.0, false});
  x.clear();
  y.clear();
  for (const StampedPose& p : ate.aligned_estimate) {
    x.push_back(p.pose.t.x());
    y.push_back(p.pose.t.y());
  }
  trajectory.add_coloured_line("estimate, coloured by its error", x, y, ate.errors,
                               "APE [" + unit + "]");
  save("trajectory.svg", trajectory.render());
  save("ate.svg", over_time("Absolute pose error", ate.times, ate.errors, ate.stats.rmse, unit));
  if (rpe) save("rpe.svg", over_time("Relative pose error", rpe->times, rpe->errors, rpe->stats.rmse, unit));
  return files;
}

}  // namespace wisp
