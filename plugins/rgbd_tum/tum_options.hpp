#pragma once
// Every key of the rgbd_tum source, declared once (wisp/option_binding.hpp).
#include <optional>
#include <string>

#include "wisp/config.hpp"

namespace wisp::tum {

struct TumOptions {
  std::string path;  ///< the sequence folder (required)
  /// The associated frames read, first to last (-1: the last).
  int first = 0;
  int last = -1;
  double max_dt_s = 0.02;      ///< colour and depth paired within this
  double depth_scale = 5000;   ///< depth units per metre
  std::string camera = "fr1";  ///< intrinsics preset
  std::optional<double> fx, fy, cx, cy;  ///< single values instead of the preset's
  std::string color_format = "bgr";
  bool groundtruth = true;
};

Schema tum_schema();
/// Reads a validated config section.
TumOptions read_tum_options(const Config& config);

}  // namespace wisp::tum
