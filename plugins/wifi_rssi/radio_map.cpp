#include "radio_map.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace wisp::wifi {
namespace {

std::map<std::string, double> strongest(const std::vector<UsableReading>& r, int n) {
  std::map<std::string, double> out;
  for (size_t i = 0; i < r.size() && static_cast<int>(i) < n; ++i) out[r[i].ap] = r[i].rssi_dbm;
  return out;
}

}  // namespace

void RadioMap::add(Fingerprint fp) {
  std::stable_sort(fp.readings.begin(), fp.readings.end(),
                   [](const UsableReading& a, const UsableReading& b) {
                     return a.rssi_dbm > b.rssi_dbm;
                   });
  entries_.push_back(std::move(fp));
}

std::vector<std::pair<double, size_t>> RadioMap::ranked(
    const std::vector<UsableReading>& scan) const {
  std::vector<std::pair<double, size_t>> out;
  if (scan.empty()) return out;
  const auto q = strongest(scan, options_.strongest);
  out.reserve(entries_.size());
  for (size_t i = 0; i < entries_.size(); ++i) {
    const auto f = strongest(entries_[i].readings, options_.strongest);
    // Over the query's strongest APs only: counting the fingerprint's other APs as well
    // would make a fingerprint with few, weak readings close to every query.
    double s = 0;
    bool shared = false;
    for (const auto& [ap, v] : q) {
      auto it = f.find(ap);
      shared = shared || it != f.end();
      const double w = it == f.end() ? options_.missing_dbm : it->second;
      s += (v - w) * (v - w);
    }
    if (shared) out.emplace_back(std::sqrt(s), i);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

std::optional<Eigen::Vector2d> RadioMap::nearest(const std::vector<UsableReading>& scan) const {
  const auto r = ranked(scan);
  if (r.empty()) return std::nullopt;
  return entries_[r.front().second].position;
}

std::vector<std::pair<size_t, double>> RadioMap::neighbours(
    const std::vector<UsableReading>& scan) const {
  const auto r = ranked(scan);
  std::vector<std::pair<size_t, double>> out;
  for (size_t i = 0; i < r.size() && static_cast<int>(i) < options_.k; ++i) {
    const double d = r[i].first + 1e-6;  // an exact match must not divide by zero
    const double w = options_.weights == "uniform"          ? 1.0
                     : options_.weights == "inverse_square" ? 1.0 / (d * d)
                                                            : 1.0 / d;
    out.emplace_back(r[i].second, w);
  }
  return out;
}

Eigen::Vector2d RadioMap::weighted_mean(const std::vector<std::pair<size_t, double>>& n) const {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double wsum = 0;
  for (const auto& [i, w] : n) {
    sum += w * entries_[i].position;
    wsum += w;
  }
  return sum / wsum;
}

Eigen::Matrix2d RadioMap::weighted_covariance(const std::vector<std::pair<size_t, double>>& n,
                                              const Eigen::Vector2d& mean) const {
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
  double wsum = 0;
  for (const auto& [i, w] : n) {
    const Eigen::Vector2d d = entries_[i].position - mean;
    sum += w * d * d.transpose();
    wsum += w;
  }
  return sum / wsum;
}

std::optional<Eigen::Vector2d> RadioMap::wknn(const std::vector<UsableReading>& scan) const {
  const auto n = neighbours(scan);
  if (n.empty()) return std::nullopt;
  return weighted_mean(n);
}

}  // namespace wisp::wifi
