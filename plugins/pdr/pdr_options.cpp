#include "pdr_options.hpp"

#include <cstdio>

namespace wisp::pdr {
namespace {

struct NumberKey {
  const char* key;
  const char* unit;
  double lo, hi;
  const char* doc;
  double& (*field)(PdrOptions&);
};

#define WISP_PDR_FIELD(member) [](PdrOptions& o) -> double& { return o.member; }

const NumberKey kNumberKeys[] = {
    {"step.lowpass_hz", "Hz", 0.1, 25,
     "Cut-off of the 4th-order Butterworth low-pass on the vertical acceleration: above the "
     "walking cadence (1.4-2.5 steps a second), below its second harmonic.",
     WISP_PDR_FIELD(step.lowpass_hz)},
    {"step.baseline_hz", "Hz", 0.001, 10,
     "Cut-off of the low-pass subtracted from the filtered signal (gravity, bias, tilt).",
     WISP_PDR_FIELD(step.baseline_hz)},
    {"step.min_swing_mps2", "m/s^2", 0, 100,
     "A peak is a step when it rises this far above the lowest value since the last step...",
     WISP_PDR_FIELD(step.min_swing_mps2)},
    {"step.relative_swing", "", 0, 10,
     "...and at least this fraction of the peak-to-peak swing of a sinusoid with the "
     "signal's recent RMS.",
     WISP_PDR_FIELD(step.relative_swing)},
    {"step.rms_time_constant_s", "s", 0.01, 100,
     "Time constant of that recent RMS.", WISP_PDR_FIELD(step.rms_time_constant_s)},
    {"step.min_interval_s", "s", 0, 10, "Shortest time between two steps' peaks.",
     WISP_PDR_FIELD(step.min_interval_s)},
    {"stride.weinberg_k", "m/(m/s^2)^0.25", 0.01, 10,
     "Weinberg's K: stride = K * (a_max - a_min)^(1/4), a in m/s^2 (walker- and "
     "carriage-dependent).",
     WISP_PDR_FIELD(stride.weinberg_k)},
    {"stride.fixed_m", "m", 0.05, 3, "Stride of stride.model: fixed.",
     WISP_PDR_FIELD(stride.fixed_m)},
    {"stride.min_m", "m", 0, 3, "Shortest stride; a shorter estimate is clamped.",
     WISP_PDR_FIELD(stride.min_m)},
    {"stride.max_m", "m", 0, 5, "Longest stride; a longer estimate is clamped.",
     WISP_PDR_FIELD(stride.max_m)},
    {"heading.gyro_time_constant_s", "s", 0, 1e4,
     "Time constant with which the heading follows the rotation vector's yaw; the gyroscope "
     "carries it in between. 0: the rotation vector alone.",
     WISP_PDR_FIELD(heading.gyro_time_constant_s)},
    {"heading.offset_rad", "rad", -7, 7,
     "Walking direction minus the device's forward (+y) axis, counter-clockwise; 0 for a phone "
     "held flat, pointing ahead.",
     WISP_PDR_FIELD(heading.offset_rad)},
    {"noise.stride_fraction", "", 0, 10,
     "Standard deviation of one stride, as a fraction of its length.",
     WISP_PDR_FIELD(noise.stride_fraction)},
    {"noise.direction_rad", "rad", 0, 3.15,
     "Standard deviation of one step's direction about the walking heading (sway).",
     WISP_PDR_FIELD(noise.direction_rad)},
    {"noise.heading_rad_per_sqrt_s", "rad/sqrt(s)", 0, 10,
     "Random walk of the heading between two measurements.",
     WISP_PDR_FIELD(noise.heading_rad_per_sqrt_s)},
    {"noise.min_sigma_m", "m", 1e-9, 100,
     "Floor of one measurement's position standard deviation (a still walker).",
     WISP_PDR_FIELD(noise.min_sigma_m)},
    {"noise.min_sigma_rad", "rad", 1e-9, 10,
     "Floor of one measurement's heading standard deviation.",
     WISP_PDR_FIELD(noise.min_sigma_rad)},
    {"max_gap_s", "s", 0.01, 1e9,
     "A pause in the IMU samples longer than this breaks the motion (next walk, dropout).",
     WISP_PDR_FIELD(max_gap_s)},
    {"gap.sigma_m", "m", 0, 1e7,
     "Standard deviation of the position change across a break (unknown).",
     WISP_PDR_FIELD(gap_sigma_m)},
    {"gap.sigma_rad", "rad", 0, 100,
     "Standard deviation of the heading change across a break.",
     WISP_PDR_FIELD(gap_sigma_rad)},
    {"stop_after_s", "s", 0.1, 1e6,
     "No step for this long: the walker stands (phone still) or moves in a way the detector "
     "does not recognise (phone moving as much as in a step).",
     WISP_PDR_FIELD(stop_after_s)},
    {"max_speed_mps", "m/s", 0, 20,
     "While the motion is unrecognised its position variance grows as walking at this speed.",
     WISP_PDR_FIELD(max_speed_mps)},
    {"absolute_heading.sigma_rad", "rad", 0, 10,
     "A heading-only PoseFix from the rotation vector's absolute (magnetic) yaw at the first "
     "cut of each walk (after each break), with this standard deviation; 0: off.",
     WISP_PDR_FIELD(absolute_heading_sigma_rad)},
};

#undef WISP_PDR_FIELD

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

Schema pdr_schema() {
  PdrOptions defaults;
  Schema s;
  s.add("stride.model", ValueType::kEnum, "weinberg", "",
        "`weinberg` (from each step's acceleration range) or `fixed` (stride.fixed_m).")
      .one_of({"weinberg", "fixed"});
  s.add("cut_streams", ValueType::kStringList, "[]", "",
        "Streams at whose sample times the motion so far is emitted (e.g. [wifi]), so the "
        "estimator has a pose exactly there; only their times are read.");
  for (const NumberKey& k : kNumberKeys)
    s.add(k.key, ValueType::kDouble, number(k.field(defaults)), k.unit, k.doc).range(k.lo, k.hi);
  return s;
}

PdrOptions read_pdr_options(const Config& c) {
  PdrOptions o;
  for (const NumberKey& k : kNumberKeys) k.field(o) = c.get_double(k.key);
  o.stride.model = c.get_string("stride.model") == "fixed" ? StrideModel::kFixed
                                                           : StrideModel::kWeinberg;
  o.cut_streams = c.get_strings("cut_streams");
  return o;
}

}  // namespace wisp::pdr
