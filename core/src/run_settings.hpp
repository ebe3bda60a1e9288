#pragma once
// The run file's own keys (run.*, evaluation.*, outputs.*, and the plugin lists the runtime
// reads itself), declared once: run_schema() and read_run_settings() both come from one
// binding (wisp/option_binding.hpp). The fusion.* keys are fusion_policy's.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wisp/config.hpp"

namespace wisp {

struct RunSettings {
  std::optional<std::string> description;
  std::optional<std::string> name;    ///< default: the config file's stem
  int64_t seed = 0;
  std::optional<std::string> output;  ///< default: out/<name>
  int64_t max_samples = 0;            ///< 0: all
  std::string log_level = "warning";
  std::string align = "se3";
  double max_time_diff_s = 0.02;
  std::vector<std::string> groundtruth_streams = {"groundtruth"};
  double rpe_delta = 0;
  std::string rpe_unit = "m";
  bool plots = true;
  std::vector<std::string> formats;  ///< besides TUM: kitti, euroc
};

/// Every top-level key of a run file, the fusion policy's included.
Schema run_schema();
/// Reads a run file's top level validated against run_schema().
RunSettings read_run_settings(const Config& run);

}  // namespace wisp
