#include "shadowing_field.hpp"

#include <cmath>

namespace wisp::sim {

ShadowingField::ShadowingField(double sigma_db, double correlation_m, int terms,
                               std::mt19937_64& rng) {
  if (sigma_db <= 0 || terms <= 0) return;
  // Frequencies from the kernel's spectrum (a Gaussian of std 1/L), phases uniform.
  std::normal_distribution<double> freq(0.0, 1.0 / correlation_m);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  for (int i = 0; i < terms; ++i) {
    const double wx = freq(rng);
    const double wy = freq(rng);
    omega_.emplace_back(wx, wy);
    phase_.push_back(phase(rng));
  }
  amplitude_ = sigma_db * std::sqrt(2.0 / terms);
}

double ShadowingField::at(const Eigen::Vector2d& p) const {
  double sum = 0;
  for (size_t i = 0; i < omega_.size(); ++i) sum += std::cos(omega_[i].dot(p) + phase_[i]);
  return amplitude_ * sum;
}

}  // namespace wisp::sim
