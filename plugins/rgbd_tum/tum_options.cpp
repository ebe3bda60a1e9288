#include "tum_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::tum {
namespace {

using O = TumOptions;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .path("path",
            "Sequence folder with rgb.txt, depth.txt and groundtruth.txt (TUM RGB-D layout), or "
            "a `wisp simulate --output` folder (then depth_scale: 1000, camera: ros).",
            [](O& o) -> std::string& { return o.path; })
      .required()
      .integer("first", "frames", 0, 1e8,
               "Index of the first associated frame read (0: the first).",
               [](O& o) -> int& { return o.first; })
      .integer("last", "frames", -1, 1e8,
               "Index of the last associated frame read (inclusive); -1: the last.",
               [](O& o) -> int& { return o.last; })
      .number("max_dt_s", "s", 0, 10,
              "Colour and depth images are paired when their timestamps differ by less than "
              "this (closest pairs first, each image once: TUM's associate.py). Unpaired images "
              "are skipped.",
              [](O& o) -> double& { return o.max_dt_s; })
      .number("depth_scale", "units/m", 1e-6, 1e9,
              "Depth image units per metre (TUM: 5000; 1000 for millimetres, as `wisp simulate` "
              "exports). Sets Image::depth_unit_m = 1/depth_scale. 0 means no depth.",
              [](O& o) -> double& { return o.depth_scale; })
      .choice("camera", {"fr1", "fr2", "fr3", "ros"},
              "Intrinsics preset: fr1 (517.3, 516.5, 318.6, 255.3), fr2 (520.9, 521.0, 325.1, "
              "249.7), fr3 (535.4, 539.2, 320.1, 247.6) — TUM's calibrated colour cameras — or "
              "ros (525, 525, 319.5, 239.5: the ROS default, and wisp simulate's camera at "
              "640x480). fx, fy, cx, cy override single values.",
              [](O& o) -> std::string& { return o.camera; })
      .optional_number("fx", "px", 1e-6, 1e7, "Focal length, instead of the preset's.",
                       [](O& o) -> std::optional<double>& { return o.fx; })
      .optional_number("fy", "px", 1e-6, 1e7, "Focal length, instead of the preset's.",
                       [](O& o) -> std::optional<double>& { return o.fy; })
      .optional_number("cx", "px", "Principal point, instead of the preset's.",
                       [](O& o) -> std::optional<double>& { return o.cx; })
      .optional_number("cy", "px", "Principal point, instead of the preset's.",
                       [](O& o) -> std::optional<double>& { return o.cy; })
      .choice("color_format", {"bgr", "rgb"},
              "Pixel order of the colour image yielded: bgr (kBgr8, OpenCV's) or rgb (kRgb8).",
              [](O& o) -> std::string& { return o.color_format; })
      .flag("groundtruth",
            "Read groundtruth.txt (then a missing file is an error) and yield the pose "
            "interpolated at each frame time within its span on stream `groundtruth`.",
            [](O& o) -> bool& { return o.groundtruth; });
  return b;
}

}  // namespace

Schema tum_schema() { return binding().schema(); }

TumOptions read_tum_options(const Config& c) { return binding().read(c); }

}  // namespace wisp::tum
