#include "wifi_csv_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::wifi_csv {
namespace {

using O = WifiCsvOptions;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .path("path", "The CSV of WiFi readings (format in README.md).",
            [](O& o) -> std::string& { return o.path; })
      .required()
      .optional_path("groundtruth",
                     "TUM trajectory (t tx ty tz qx qy qz qw) of the device, interpolated at "
                     "each scan time; scans outside its span are dropped. Without it only `wifi` "
                     "is yielded.",
                     [](O& o) -> std::optional<std::string>& { return o.groundtruth; })
      .choice("role", {"map", "test", "both"},
              "Where the ground-truth pose of each scan goes: map (survey_pose), test "
              "(groundtruth) or both.",
              [](O& o) -> std::string& { return o.role; })
      .text("stream_prefix", "Prefix of the stream names (wifi, survey_pose, groundtruth).",
            [](O& o) -> std::string& { return o.stream_prefix; });
  return b;
}

}  // namespace

Schema wifi_csv_schema() { return binding().schema(); }

WifiCsvOptions read_wifi_csv_options(const Config& c) { return binding().read(c); }

}  // namespace wisp::wifi_csv
