#include "pdr_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::pdr {
namespace {

// Long by design: the options' table, one binding a key; split, the table would scatter.
const OptionBinding<PdrOptions>& binding() {
  static const auto b = OptionBinding<PdrOptions>()
      .choice("stride.model", {"weinberg", "fixed"},
              "`weinberg` (from each step's acceleration range) or `fixed` (stride.fixed_m).",
              [](PdrOptions& o) -> std::string& { return o.stride_model; })
      .strings("cut_streams",
               "Streams at whose sample times the motion so far is emitted (e.g. [wifi]), so "
               "the estimator has a pose exactly there; only their times are read.",
               [](PdrOptions& o) -> std::vector<std::string>& { return o.cut_streams; })
      .number("step.lowpass_hz", "Hz", 0.1, 25,
              "Cut-off of the 4th-order Butterworth low-pass on the vertical acceleration: above the "
              "walking cadence (1.4-2.5 steps a second), below its second harmonic.",
              [](PdrOptions& o) -> double& { return o.step.lowpass_hz; })
      .number("step.baseline_hz", "Hz", 0.001, 10,
              "Cut-off of the low-pass subtracted from the filtered signal (gravity, bias, tilt).",
              [](PdrOptions& o) -> double& { return o.step.baseline_hz; })
      .number("step.min_swing_mps2", "m/s^2", 0, 100,
              "A peak is a step when it rises this far above the lowest value since the last step...",
              [](PdrOptions& o) -> double& { return o.step.min_swing_mps2; })
      .number("step.relative_swing", "", 0, 10,
              "...and at least this fraction of the peak-to-peak swing of a sinusoid with the "
              "signal's recent RMS.",
              [](PdrOptions& o) -> double& { return o.step.relative_swing; })
      .number("step.rms_time_constant_s", "s", 0.01, 100,
              "Time constant of that recent RMS.",
              [](PdrOptions& o) -> double& { return o.step.rms_time_constant_s; })
      .number("step.min_interval_s", "s", 0, 10,
              "Shortest time between two steps' peaks.",
              [](PdrOptions& o) -> double& { return o.step.min_interval_s; })
      .number("stride.weinberg_k", "m/(m/s^2)^0.25", 0.01, 10,
              "Weinberg's K: stride = K * (a_max - a_min)^(1/4), a in m/s^2 (walker- and "
              "carriage-dependent).",
              [](PdrOptions& o) -> double& { return o.stride.weinberg_k; })
      .number("stride.fixed_m", "m", 0.05, 3,
              "Stride of stride.model: fixed.",
              [](PdrOptions& o) -> double& { return o.stride.fixed_m; })
      .number("stride.min_m", "m", 0, 3,
              "Shortest stride; a shorter estimate is clamped.",
              [](PdrOptions& o) -> double& { return o.stride.min_m; })
      .number("stride.max_m", "m", 0, 5,
              "Longest stride; a longer estimate is clamped.",
              [](PdrOptions& o) -> double& { return o.stride.max_m; })
      .number("heading.gyro_time_constant_s", "s", 0, 1e4,
              "Time constant with which the heading follows the rotation vector's yaw; the gyroscope "
              "carries it in between. 0: the rotation vector alone.",
              [](PdrOptions& o) -> double& { return o.heading.gyro_time_constant_s; })
      .number("heading.offset_rad", "rad", -7, 7,
              "Walking direction minus the device's forward (+y) axis, counter-clockwise; 0 for a phone "
              "held flat, pointing ahead.",
              [](PdrOptions& o) -> double& { return o.heading.offset_rad; })
      .number("noise.stride_fraction", "", 0, 10,
              "Standard deviation of one stride, as a fraction of its length.",
              [](PdrOptions& o) -> double& { return o.noise.stride_fraction; })
      .number("noise.direction_rad", "rad", 0, 3.15,
              "Standard deviation of one step's direction about the walking heading (sway).",
              [](PdrOptions& o) -> double& { return o.noise.direction_rad; })
      .number("noise.heading_rad_per_sqrt_s", "rad/sqrt(s)", 0, 10,
              "Random walk of the heading between two measurements.",
              [](PdrOptions& o) -> double& { return o.noise.heading_rad_per_sqrt_s; })
      .number("noise.min_sigma_m", "m", 1e-9, 100,
              "Floor of one measurement's position standard deviation (a still walker).",
              [](PdrOptions& o) -> double& { return o.noise.min_sigma_m; })
      .number("noise.min_sigma_rad", "rad", 1e-9, 10,
              "Floor of one measurement's heading standard deviation.",
              [](PdrOptions& o) -> double& { return o.noise.min_sigma_rad; })
      .number("max_gap_s", "s", 0.01, 1e9,
              "A pause in the IMU samples longer than this breaks the motion (next walk, dropout).",
              [](PdrOptions& o) -> double& { return o.max_gap_s; })
      .number("gap.sigma_m", "m", 0, 1e7,
              "Standard deviation of the position change across a break (unknown).",
              [](PdrOptions& o) -> double& { return o.gap_sigma_m; })
      .number("gap.sigma_rad", "rad", 0, 100,
              "Standard deviation of the heading change across a break.",
              [](PdrOptions& o) -> double& { return o.gap_sigma_rad; })
      .number("stop_after_s", "s", 0.1, 1e6,
              "No step for this long: the walker stands (phone still) or moves in a way the detector "
              "does not recognise (phone moving as much as in a step).",
              [](PdrOptions& o) -> double& { return o.stop_after_s; })
      .number("max_speed_mps", "m/s", 0, 20,
              "While the motion is unrecognised its position variance grows as walking at this speed.",
              [](PdrOptions& o) -> double& { return o.max_speed_mps; })
      .number("absolute_heading.sigma_rad", "rad", 0, 10,
              "A heading-only PoseFix from the rotation vector's absolute (magnetic) yaw at the first "
              "cut of each walk (after each break), with this standard deviation; 0: off.",
              [](PdrOptions& o) -> double& { return o.absolute_heading_sigma_rad; });
  return b;
}

}  // namespace

Schema pdr_schema() { return binding().schema(); }

PdrOptions read_pdr_options(const Config& c) {
  PdrOptions o = binding().read(c);
  o.stride.model = o.stride_model == "fixed" ? StrideModel::kFixed : StrideModel::kWeinberg;
  return o;
}

}  // namespace wisp::pdr
