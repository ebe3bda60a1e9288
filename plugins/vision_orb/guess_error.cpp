#include "guess_error.hpp"

#include "motion_error.hpp"

#include <algorithm>
#include <array>

#include <Eigen/Dense>

namespace wisp::vision {
namespace {

// Least squares of V(h) ≈ c + a h + b h² in relative terms, every term >= 0: the best of the
// fits on each subset of the three terms whose coefficients all come out non-negative.
std::array<double, 3> fit_growth(const std::vector<std::pair<int, double>>& v) {
  std::array<double, 3> best{0, 0, 0};
  double best_cost = -1;
  for (int mask = 1; mask < 8; ++mask) {
    std::vector<int> terms;
    for (int t = 0; t < 3; ++t)
      if (mask & (1 << t)) terms.push_back(t);
    Eigen::MatrixXd A(v.size(), terms.size());
    Eigen::VectorXd y(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      const double h = v[i].first, w = 1.0 / std::max(v[i].second, 1e-30);
      for (size_t j = 0; j < terms.size(); ++j) A(i, j) = w * std::pow(h, terms[j]);
      y(i) = 1.0;
    }
    const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
    if (!x.allFinite() || (x.array() < 0).any()) continue;
    const double cost = (A * x - y).squaredNorm();
    if (best_cost >= 0 && cost >= best_cost) continue;
    best_cost = cost;
    best = {0, 0, 0};
    for (size_t j = 0; j < terms.size(); ++j) best[terms[j]] = x(j);
  }
  return best;
}

}  // namespace

void GuessError::add_tracked(const Eigen::Isometry3d& T_wc,
                             const std::optional<Eigen::Isometry3d>& guess) {
  if (broken_) ++run_, broken_ = false;
  frames_.push_back({T_wc, guess, run_});
  if (guess && frames_.size() >= 2 && frames_[frames_.size() - 2].run == run_) ++guesses_;
}

void GuessError::add_break() { broken_ = true; }

std::vector<std::pair<int, Vector6d>> GuessError::spread(bool robust) const {
  std::vector<std::pair<int, Vector6d>> out;
  std::vector<int> horizons;
  for (int h = 1; h <= max_horizon_; h *= 2) horizons.push_back(h);
  std::vector<std::vector<Vector6d>> err(horizons.size());
  // The guess made for frame i (from the frames before it) is carried from frame i - 1.
  for (size_t i = 1; i < frames_.size(); ++i) {
    const Entry& e = frames_[i];
    if (!e.guess || frames_[i - 1].run != e.run) continue;
    const Eigen::Isometry3d& from = frames_[i - 1].T_wc;
    Eigen::Isometry3d carried = Eigen::Isometry3d::Identity();
    size_t hi = 0;
    for (int h = 1; h <= max_horizon_ && hi < horizons.size(); ++h) {
      const size_t j = i - 1 + static_cast<size_t>(h);
      if (j >= frames_.size() || frames_[j].run != e.run) break;
      carried = carried * *e.guess;
      if (h != horizons[hi]) continue;
      const Vector6d r = log_of(carried.inverse() * (from.inverse() * frames_[j].T_wc));
      if (r.allFinite()) err[hi].push_back(r);
      ++hi;
    }
  }
  for (size_t k = 0; k < horizons.size(); ++k) {
    if (err[k].size() < min_samples_) break;
    Vector6d v;
    std::vector<double> sq(err[k].size());
    for (int c = 0; c < 6; ++c) {
      double sum = 0;
      for (size_t i = 0; i < sq.size(); ++i) sum += sq[i] = err[k][i](c) * err[k][i](c);
      if (!robust) {
        v(c) = sum / static_cast<double>(sq.size());
        continue;
      }
      v(c) = median_in_place(sq) / kChi2MedianOneDof;
    }
    out.emplace_back(horizons[k], v);
  }
  return out;
}

GuessGrowth GuessError::growth(bool robust) const {
  GuessGrowth g;
  if (!ready()) return g;
  const auto s = spread(robust);
  if (s.empty()) return g;
  for (int c = 0; c < 6; ++c) {
    std::vector<std::pair<int, double>> v;
    for (const auto& [h, var] : s) v.emplace_back(h, var(c));
    const auto x = fit_growth(v);
    g.c(c) = x[0], g.a(c) = x[1], g.b(c) = x[2];
  }
  return g;
}

}  // namespace wisp::vision
