#pragma once
// Every key of the pdr sensor, declared once: the default lives in the options structs, and
// one table row binds a member to its key, unit, range and doc (schema and reading both come
// from it).
#include <string>
#include <vector>

#include "heading_filter.hpp"
#include "motion_increment.hpp"
#include "step_detector.hpp"
#include "stride_model.hpp"
#include "wisp/config.hpp"

namespace wisp::pdr {

struct PdrOptions {
  StepDetectorOptions step;
  StrideOptions stride;
  /// The key's text of stride.model ("weinberg" or "fixed"); read into stride.model.
  std::string stride_model = "weinberg";
  HeadingFilterOptions heading;
  StepNoise noise;
  /// Streams at whose sample times the motion so far is emitted (e.g. the WiFi scans), so the
  /// estimator has a pose exactly there; only their times are read.
  std::vector<std::string> cut_streams;
  /// A pause in the IMU samples longer than this, s, breaks the motion: the next walk (or the
  /// same one after a dropout) starts from an unknown place.
  double max_gap_s = 1.0;
  /// Standard deviation of the position change across such a break, m, and of the heading
  /// change, rad: both unknown.
  double gap_sigma_m = 1000.0;
  double gap_sigma_rad = M_PI;
  /// No step for this long, s, with the phone still: the walker stands. With the phone moving
  /// as much as in a step but no step found (swinging, carried in a hand), the motion is
  /// unknown and its covariance grows as walking at `max_speed_mps` would.
  double stop_after_s = 1.5;
  double max_speed_mps = 1.5;
  /// Emit a heading-only PoseFix with this standard deviation, rad, at the first cut of each
  /// walk (after each break), from the rotation vector's absolute (magnetic) yaw; 0: off, the
  /// motion is relative only.
  double absolute_heading_sigma_rad = 0.0;
};

/// The schema of every key, defaults taken from PdrOptions{}.
Schema pdr_schema();
/// Reads a validated config section.
PdrOptions read_pdr_options(const Config& config);

}  // namespace wisp::pdr
