#pragma once
// Step detection on the vertical acceleration of a walker's phone: each step is one bounce of
// the body, a peak (heel strike) after a valley, picked from the low-passed signal.
#include <optional>

#include "biquad.hpp"

namespace wisp::pdr {

struct StepDetectorOptions {
  /// Cut-off of the 4th-order Butterworth low-pass on the acceleration, Hz: above the walking
  /// cadence (1.4-2.5 steps a second), below its second harmonic, so a step is one peak.
  double lowpass_hz = 2.5;
  /// Cut-off of the low-pass whose output is subtracted (gravity, sensor bias, tilt), Hz: far
  /// below the cadence.
  double baseline_hz = 0.3;
  /// A peak is a step when it rises this far above the lowest value since the last step,
  /// m/s² (about 0.1 g: more than the phone's jitter while the walker stands and turns) ...
  double min_swing_mps2 = 1.0;
  /// ... and at least this fraction of the peak-to-peak swing of a sinusoid with the signal's
  /// recent RMS (over `rms_time_constant_s`): a step of a walk, not a tremor within it.
  double relative_swing = 0.5;
  double rms_time_constant_s = 2.0;
  /// Shortest time between two steps, s (a cadence of 3.3 steps a second).
  double min_interval_s = 0.3;
};

/// One detected step, at its peak: the swing is peak minus the valley before it (m/s²).
struct Step {
  double t = 0;
  double peak_mps2 = 0;
  double valley_mps2 = 0;
  double swing() const { return peak_mps2 - valley_mps2; }
};

/// Online detector, fed one acceleration sample at a time in time order. A peak is known one
/// sample after it.
class StepDetector {
 public:
  explicit StepDetector(const StepDetectorOptions& options = {});

  /// Adds the acceleration at t (vertical component in the world, or the norm when the
  /// orientation is unknown), m/s². Returns the step whose peak the previous sample was.
  std::optional<Step> add(double t, double accel_mps2);
  /// Forgets the signal's history (after a gap in the samples).
  void reset();
  /// Recent RMS of the filtered signal about its baseline, m/s².
  double rms() const { return std::sqrt(mean_square_); }

 private:
  StepDetectorOptions o_;
  LowPassBiquad lp1_, lp2_, baseline_;
  bool started_ = false;
  int seen_ = 0;
  double last_t_ = 0;
  double prev_ = 0, prev_t_ = 0, prev2_ = 0;  // the last two filtered values
  double valley_ = 0;
  double mean_square_ = 0;
  double last_step_t_ = -1e300;
};

}  // namespace wisp::pdr
