#include "run_settings.hpp"

#include "fusion_policy.hpp"
#include "wisp/option_binding.hpp"

namespace wisp {
namespace {

using O = RunSettings;

// Long by design: the options' table, one binding a key; split, the table would scatter.
const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .optional_text("description", "What this run is for (free text).",
                     [](O& o) -> std::optional<std::string>& { return o.description; })
      .optional_text("run.name", "Name of the run; default: the config file's name without extension.",
                     [](O& o) -> std::optional<std::string>& { return o.name; })
      .integer("run.seed", "", 0, 9.2e18,
               "Seed of every random choice; each plugin instance gets its own seed derived from "
               "it and its name.",
               [](O& o) -> int64_t& { return o.seed; })
      .optional_text("run.output",
                     "Output folder, relative to the current directory; default out/<run.name>. "
                     "`--output` overrides it.",
                     [](O& o) -> std::optional<std::string>& { return o.output; })
      .integer("run.max_samples", "samples", 0, 9.2e18, "Stop after this many samples (0: all).",
               [](O& o) -> int64_t& { return o.max_samples; })
      .choice("run.log_level", {"debug", "info", "warning", "error", "off"},
              "Messages the plugins' loggers show on standard error: debug, info, warning, error "
              "or off (each level shows itself and those above it).",
              [](O& o) -> std::string& { return o.log_level; })
      .structured("plugin_path", ValueType::kStringList, "[]", "",
                  "Extra folders searched first for plugins, relative to this file.")
      .read_by_plugin("sources", ValueType::kList, "",
                      "Sources: a list of {type: <plugin>, name: <instance>, ...plugin keys}.")
      .required()
      .structured("sensors", ValueType::kList, "[]", "",
                  "Sensors: a list of {type, name, inputs: [streams], ...plugin keys}; without "
                  "inputs a sensor gets every sample it accepts.")
      .structured("codecs", ValueType::kList, "[]", "",
                  "Codecs that decode encoded image streams: a list of {type, name, ...}.")
      .read_by_plugin("estimator", ValueType::kMap, "",
                      "The estimator: {type: graph|<plugin>, ...plugin keys}.")
      .required()
      .choice("evaluation.align", {"none", "se3", "sim3", "origin", "se2", "sim2"},
              "Alignment of the estimate to ground truth before the ATE.",
              [](O& o) -> std::string& { return o.align; })
      .number("evaluation.max_time_diff_s", "s", 0, 1e9,
              "Largest time difference for associating estimate and ground-truth poses.",
              [](O& o) -> double& { return o.max_time_diff_s; })
      .strings("evaluation.groundtruth_streams",
               "Streams of ground-truth poses the estimate is evaluated against (a source's other "
               "pose streams, e.g. survey poses used for mapping, are not).",
               [](O& o) -> std::vector<std::string>& { return o.groundtruth_streams; })
      .number("evaluation.rpe_delta", "", 0, 1e12, "RPE pair spacing in rpe_unit (0: no RPE).",
              [](O& o) -> double& { return o.rpe_delta; })
      .choice("evaluation.rpe_unit", {"f", "m", "s"}, "Unit of rpe_delta: frames, metres, seconds.",
              [](O& o) -> std::string& { return o.rpe_unit; })
      .flag("outputs.plots", "Write the SVG plots.", [](O& o) -> bool& { return o.plots; })
      .strings("outputs.formats",
               "Trajectory formats written besides TUM (trajectory.tum, always): kitti (the "
               "estimate's poses matched to the truth and the matched truth, pose i with pose i, "
               "as trajectory.kitti / groundtruth.kitti with trajectory_kitti_times.txt), euroc "
               "(trajectory_euroc.csv, groundtruth_euroc.csv).",
               [](O& o) -> std::vector<std::string>& { return o.formats; });
  return b;
}

}  // namespace

Schema run_schema() {
  Schema s = binding().schema();
  FusionPolicy::add_schema(s);
  return s;
}

RunSettings read_run_settings(const Config& run) { return binding().read(run); }

}  // namespace wisp
