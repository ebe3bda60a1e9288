#pragma once
// Everything a finished run produced, handed to the output writers (trajectory files, metrics,
// report, plots, provenance). Plain data: the runtime fills it, the writers only read it.
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "wisp/estimate.hpp"
#include "wisp/evaluation.hpp"
#include "wisp/measurement.hpp"
#include "wisp/plugin.hpp"
#include "wisp/source.hpp"

namespace wisp {

/// One plugin instance of the run, as provenance and the report name it.
struct PluginInstanceInfo {
  std::string instance;  ///< name in the config (e.g. "odom")
  std::string type;      ///< plugin name (e.g. "odometry")
  std::string version;
  PluginKind kind = PluginKind::kSource;
  std::string file;      ///< shared library path, or "built-in"
};

struct RunRecord {
  std::string name;                    ///< run.name
  uint64_t seed = 0;                   ///< run.seed
  std::string config_path;             ///< as given on the command line
  std::string config_yaml;             ///< the effective config (includes, overrides, defaults)
  std::vector<std::string> overrides;  ///< the --set assignments
  std::string command_line;
  std::vector<PluginInstanceInfo> plugins;

  Trajectory estimate;     ///< the estimator's final trajectory
  Trajectory online;       ///< the estimator's latest pose after each step (what a robot sees)
  Trajectory groundtruth;  ///< ground-truth samples of the sources, if any
  std::vector<LandmarkEstimate> landmarks;
  std::vector<LandmarkEstimate> groundtruth_landmarks;
  /// Landmarks a sensor maps itself (Sensor::mapped_landmarks(), e.g. wifi_rssi's APs), by
  /// instance; only instances that mapped some.
  std::map<std::string, std::vector<LandmarkEstimate>> sensor_landmarks;
  std::vector<MarkedSpan> marked_spans;  ///< the sources' marked stretches, for the plots

  /// Per sensor instance: its health reports (smallest eigenvalue over time).
  std::map<std::string, std::vector<HealthReport>> health;
  /// The estimator's smallest eigenvalue after each update (t, value); NaN values skipped.
  std::vector<std::pair<double, double>> estimator_eigenvalues;

  /// fusion.mode degeneracy: the primary sensor and the threshold on its smallest eigenvalue
  /// below which the fallbacks' fixes pass (empty / NaN in other modes).
  std::string fusion_primary;
  double fusion_threshold = std::numeric_limits<double>::quiet_NaN();

  /// Per plugin instance: its metrics() at the end of the run.
  std::map<std::string, Metrics> plugin_metrics;
  /// Per sensor instance: samples it processed and measurements it produced.
  std::map<std::string, std::pair<size_t, size_t>> sensor_counts;

  size_t samples = 0;              ///< samples processed
  size_t frames_undecodable = 0;   ///< frames of live sources dropped because a codec failed
  size_t late_samples = 0;         ///< samples of live sources older than one before them, used
  std::vector<double> step_ms;     ///< wall time of each step (one sample through sensors+estimator)
  double runtime_s = 0;            ///< wall time of the whole run (excluding output writing)

  AteOptions ate_options;          ///< from the `evaluation:` section
  RpeOptions rpe_options;
  bool rpe_enabled = false;
  bool plots = true;
  std::vector<std::string> trajectory_formats;  ///< outputs.formats: "kitti", "euroc"
};

}  // namespace wisp
