#include "sevenscenes_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::sevenscenes {
namespace {

using O = SevenScenesOptions;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .path("path",
            "Sequence folder with frame-NNNNNN.{color.jpg,depth.png,pose.txt} and "
            "camera-intrinsics.txt, e.g. ../shared/data/rgbd/7scenes.",
            [](O& o) -> std::string& { return o.path; })
      .required()
      .integer("first", "frames", 0, 1e7, "Index of the first frame read.",
               [](O& o) -> int& { return o.first; })
      .integer("last", "frames", -1, 1e7,
               "Index of the last frame read (inclusive); -1: the last frame in the folder.",
               [](O& o) -> int& { return o.last; })
      .number("rate_hz", "Hz", 1e-3, 1e4,
              "Frame rate; frame i is yielded at t = i / rate_hz (the files have no timestamps).",
              [](O& o) -> double& { return o.rate_hz; })
      .number("depth_scale", "units/m", 1e-6, 1e9,
              "Depth image units per metre (7-Scenes: millimetres). Sets Image::depth_unit_m = "
              "1/depth_scale. Values 0 and 65535 are passed through unchanged: both mean no "
              "depth.",
              [](O& o) -> double& { return o.depth_scale; })
      .choice("color_format", {"bgr", "rgb"},
              "Pixel order of the colour image yielded: bgr (kBgr8, OpenCV's) or rgb (kRgb8).",
              [](O& o) -> std::string& { return o.color_format; })
      .flag("groundtruth",
            "Yield frame-N.pose.txt on stream `groundtruth` (a missing pose file is then an "
            "error).",
            [](O& o) -> bool& { return o.groundtruth; })
      .optional_numbers(
          "intrinsics", "px",
          "[fx, fy, cx, cy] instead of camera-intrinsics.txt (7-Scenes: 585, 585, 320, 240).",
          [](O& o) -> std::optional<std::vector<double>>& { return o.intrinsics; });
  return b;
}

}  // namespace

Schema sevenscenes_schema() { return binding().schema(); }

SevenScenesOptions read_sevenscenes_options(const Config& c) { return binding().read(c); }

}  // namespace wisp::sevenscenes
