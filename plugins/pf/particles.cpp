#include "particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace wisp::pf {

std::vector<double> ParticleSet::weights() const {
  std::vector<double> w(size(), 0.0);
  const double top = log_w.empty() ? -INFINITY : *std::max_element(log_w.begin(), log_w.end());
  if (!std::isfinite(top)) return w;
  double sum = 0;
  for (size_t i = 0; i < size(); ++i) sum += w[i] = std::exp(log_w[i] - top);
  for (double& v : w) v /= sum;
  return w;
}

void ParticleSet::normalise() {
  const std::vector<double> w = weights();
  for (size_t i = 0; i < size(); ++i) log_w[i] = w[i] > 0 ? std::log(w[i]) : -INFINITY;
}

bool ParticleSet::all_dead() const {
  return std::none_of(log_w.begin(), log_w.end(), [](double v) { return std::isfinite(v); });
}

double effective_sample_size(const std::vector<double>& w) {
  double s2 = 0;
  for (double v : w) s2 += v * v;
  return s2 > 0 ? 1.0 / s2 : 0.0;
}

std::vector<size_t> low_variance_indices(const std::vector<double>& w, double u) {
  const size_t n = w.size();
  std::vector<size_t> out(n);
  double cumulative = w.empty() ? 0.0 : w[0];
  size_t i = 0;
  for (size_t m = 0; m < n; ++m) {
    const double pointer = (u + double(m)) / double(n);
    while (pointer > cumulative && i + 1 < n) cumulative += w[++i];
    out[m] = i;
  }
  return out;
}

Eigen::Vector3d weighted_mean(const ParticleSet& p, const std::vector<double>& w) {
  double sx = 0, sy = 0, sc = 0, ss = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    sx += w[i] * p.x[i];
    sy += w[i] * p.y[i];
    sc += w[i] * std::cos(p.theta[i]);
    ss += w[i] * std::sin(p.theta[i]);
  }
  return Eigen::Vector3d(sx, sy, std::atan2(ss, sc));
}

PoseSummary summarise(const ParticleSet& p, const std::vector<double>& w, double mass) {
  PoseSummary s;
  s.mean = weighted_mean(p, w);
  std::vector<std::pair<double, double>> by_distance;  // (distance, weight)
  by_distance.reserve(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    if (!(w[i] > 0)) continue;
    double dth = std::remainder(p.theta[i] - s.mean.z(), 2.0 * M_PI);
    const Eigen::Vector3d d(p.x[i] - s.mean.x(), p.y[i] - s.mean.y(), dth);
    s.covariance += w[i] * d * d.transpose();
    by_distance.emplace_back(d.head<2>().norm(), w[i]);
  }
  std::sort(by_distance.begin(), by_distance.end());
  double held = 0;
  for (const auto& [d, wi] : by_distance) {
    held += wi;
    s.radius = d;
    if (held >= mass) break;
  }
  return s;
}

}  // namespace wisp::pf
