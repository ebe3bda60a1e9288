#include "step_detector.hpp"

#include <algorithm>
#include <cmath>

namespace wisp::pdr {

StepDetector::StepDetector(const StepDetectorOptions& o)
    : o_(o), lp1_(o.lowpass_hz, 0.54119610), lp2_(o.lowpass_hz, 1.30656296),
      baseline_(o.baseline_hz, M_SQRT1_2) {}

void StepDetector::reset() {
  lp1_.reset();
  lp2_.reset();
  baseline_.reset();
  started_ = false;
  seen_ = 0;
  mean_square_ = 0;
  last_step_t_ = -1e300;
}

std::optional<Step> StepDetector::add(double t, double a) {
  if (!std::isfinite(a)) return std::nullopt;
  const double dt = started_ ? t - last_t_ : 0.0;
  if (started_ && !(dt > 0)) return std::nullopt;
  started_ = true;
  last_t_ = t;
  const double smooth = lp2_.add(lp1_.add(a, dt), dt);
  const double f = smooth - baseline_.add(smooth, dt);
  mean_square_ += dt / (o_.rms_time_constant_s + dt) * (f * f - mean_square_);

  std::optional<Step> step;
  if (seen_ >= 2) {
    valley_ = std::min(valley_, prev_);
    const bool peak = prev_ > prev2_ && prev_ >= f;
    if (peak) {
      const double swing = prev_ - valley_;
      const double needed =
          std::max(o_.min_swing_mps2, o_.relative_swing * 2.0 * M_SQRT2 * rms());
      if (swing >= needed && prev_t_ - last_step_t_ >= o_.min_interval_s) {
        step = Step{prev_t_, prev_, valley_};
        last_step_t_ = prev_t_;
        valley_ = prev_;
      }
    }
  } else {
    valley_ = f;
  }
  ++seen_;
  prev2_ = prev_;
  prev_ = f;
  prev_t_ = t;
  return step;
}

}  // namespace wisp::pdr
