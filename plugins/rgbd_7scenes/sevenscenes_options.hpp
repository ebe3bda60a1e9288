#pragma once
// Every key of the rgbd_7scenes source, declared once (wisp/option_binding.hpp).
#include <optional>
#include <string>
#include <vector>

#include "wisp/config.hpp"

namespace wisp::sevenscenes {

struct SevenScenesOptions {
  std::string path;  ///< the sequence folder (required)
  /// The frames read, first to last (-1: the last in the folder).
  int first = 0;
  int last = -1;
  double rate_hz = 30;  ///< frame i is at i / rate_hz
  double depth_scale = 1000;  ///< depth units per metre
  std::string color_format = "bgr";
  bool groundtruth = true;
  /// [fx, fy, cx, cy] instead of camera-intrinsics.txt.
  std::optional<std::vector<double>> intrinsics;
};

Schema sevenscenes_schema();
/// Reads a validated config section.
SevenScenesOptions read_sevenscenes_options(const Config& config);

}  // namespace wisp::sevenscenes
