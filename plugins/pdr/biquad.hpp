#pragma once
// A second-order low-pass section (Butterworth by the bilinear transform), designed for each
// sample's own time step: phone IMU samples come at a near-constant rate with jitter and the
// odd gap, and the filter must stay causal for an online sensor.
#include <cmath>

namespace wisp::pdr {

class LowPassBiquad {
 public:
  /// `cutoff_hz`: -3 dB frequency; `q`: 1/√2 for one Butterworth section, 0.5412 and 1.3066
  /// for the two sections of a 4th-order Butterworth.
  LowPassBiquad(double cutoff_hz, double q) : fc_(cutoff_hz), q_(q) {}

  /// Filters one sample taken dt seconds after the previous one (the first sets the state).
  double add(double x, double dt) {
    if (!started_) {
      started_ = true;
      x1_ = x2_ = y1_ = y2_ = x;
      return x;
    }
    // Bilinear transform with pre-warping; a cut-off at or above Nyquist passes everything.
    const double w = M_PI * fc_ * dt;
    if (!(w < 0.49 * M_PI)) {
      x2_ = x1_;
      x1_ = x;
      y2_ = y1_;
      y1_ = x;
      return x;
    }
    const double k = std::tan(w), k2 = k * k, norm = 1.0 / (1.0 + k / q_ + k2);
    const double b0 = k2 * norm, b1 = 2.0 * b0, a1 = 2.0 * (k2 - 1.0) * norm,
                 a2 = (1.0 - k / q_ + k2) * norm;
    const double y = b0 * x + b1 * x1_ + b0 * x2_ - a1 * y1_ - a2 * y2_;
    x2_ = x1_;
    x1_ = x;
    y2_ = y1_;
    y1_ = y;
    return y;
  }
  void reset() { started_ = false; }

 private:
  double fc_, q_;
  bool started_ = false;
  double x1_ = 0, x2_ = 0, y1_ = 0, y2_ = 0;
};

}  // namespace wisp::pdr
