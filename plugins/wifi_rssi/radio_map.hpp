#pragma once
// Fingerprints recorded while mapping, (pose, RSSI vector), and the classic localisation on
// them: nearest neighbour and weighted k-nearest neighbours in signal space,
// dis = sqrt(Σ (rss_i − rss'_i)²) over the query's strongest APs, against the strongest APs
// of each fingerprint (a fingerprint sharing none of them is never a neighbour).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scan_filter.hpp"

namespace wisp::wifi {

struct Fingerprint {
  double t = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::vector<UsableReading> readings;  ///< strongest first
};

struct RadioMapOptions {
  int strongest = 10;      ///< APs of each scan compared (the strongest ones)
  int k = 3;               ///< neighbours averaged by WKNN
  /// WKNN weights: uniform, inverse_distance (1/dis) or inverse_square (1/dis²).
  std::string weights = "inverse_distance";
  double missing_dbm = -100;  ///< a query AP the fingerprint lacks counts as this
};

class RadioMap {
 public:
  explicit RadioMap(RadioMapOptions options) : options_(std::move(options)) {}
  void add(Fingerprint fp);
  /// The position of the closest fingerprint; nullopt when no fingerprint shares an AP with
  /// the scan.
  std::optional<Eigen::Vector2d> nearest(const std::vector<UsableReading>& scan) const;
  /// Weighted mean of the k closest fingerprints' positions.
  std::optional<Eigen::Vector2d> wknn(const std::vector<UsableReading>& scan) const;
  /// The k closest fingerprints, closest first, as (index into entries(), WKNN weight, not
  /// normalised); empty when no fingerprint shares an AP with the scan.
  std::vector<std::pair<size_t, double>> neighbours(const std::vector<UsableReading>& scan) const;
  /// Weighted mean of the positions of `n` (as returned by neighbours()).
  Eigen::Vector2d weighted_mean(const std::vector<std::pair<size_t, double>>& n) const;
  /// Weighted covariance of the positions of `n` about `mean`, m².
  Eigen::Matrix2d weighted_covariance(const std::vector<std::pair<size_t, double>>& n,
                                      const Eigen::Vector2d& mean) const;
  const std::vector<Fingerprint>& entries() const { return entries_; }

 private:
  /// (distance, index) of every fingerprint, closest first.
  std::vector<std::pair<double, size_t>> ranked(const std::vector<UsableReading>& scan) const;
  RadioMapOptions options_;
  std::vector<Fingerprint> entries_;
};

}  // namespace wisp::wifi
