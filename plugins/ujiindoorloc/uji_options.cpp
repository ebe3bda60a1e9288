#include "uji_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::uji {
namespace {

using O = UjiOptions;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .path("file", "UJIIndoorLoc CSV, e.g. ../shared/data/wifi/ujiindoorloc/trainingData.csv.",
            [](O& o) -> std::string& { return o.file; })
      .required()
      .choice("role", {"map", "test", "both"},
              "What the rows of `file` are for: map (poses on survey_pose), test (on "
              "groundtruth) or both (each row on both).",
              [](O& o) -> std::string& { return o.role; })
      .optional_path("test_file",
                     "A second CSV (e.g. validationData.csv) whose rows follow those of `file`, "
                     "always as test rows (poses on groundtruth).",
                     [](O& o) -> std::optional<std::string>& { return o.test_file; })
      .integers("buildings", "", "Keep only rows of these BUILDINGIDs (0, 1, 2); empty: all.",
                [](O& o) -> std::vector<int64_t>& { return o.filter.buildings; })
      .range(0, 1000)
      .integers("floors", "", "Keep only rows of these FLOORs; empty: all.",
                [](O& o) -> std::vector<int64_t>& { return o.filter.floors; })
      .range(-100, 1000)
      .number("period_s", "s", 1e-6, 1e6,
              "Time between rows: row r (0-based over file, then test_file) is at r × period_s.",
              [](O& o) -> double& { return o.period_s; })
      .number("floor_height_m", "m", 0, 1000,
              "z of a pose is FLOOR × this, so floor errors show in 3-D and the floor is "
              "round(z / floor_height_m); 0 puts every pose at z = 0.",
              [](O& o) -> double& { return o.floor_height_m; })
      .numbers("origin", "m",
               "[x0, y0] subtracted from (LONGITUDE, LATITUDE) to make coordinates small.",
               [](O& o) -> std::vector<double>& { return o.origin; })
      .text("stream_prefix",
            "Prefix of the stream names (wifi, survey_pose, groundtruth), to run two sources.",
            [](O& o) -> std::string& { return o.stream_prefix; });
  return b;
}

}  // namespace

Schema uji_schema() { return binding().schema(); }

UjiOptions read_uji_options(const Config& c) { return binding().read(c); }

}  // namespace wisp::uji
