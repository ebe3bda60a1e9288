#include "fix_calibration.hpp"

#include <algorithm>

namespace wisp::wifi {
namespace {

constexpr double kChi2MedianDof2 = 1.3862943611198906;  // 2 ln 2

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

FixInflation calibrate_fix_covariances(const std::vector<CalibrationScan>& scans,
                                       const FixCalibrationOptions& o,
                                       const ApMapperOptions& mapper_options,
                                       const TrackerOptions& tracker_options,
                                       const RadioMapOptions& radio_options) {
  // Walk index of each scan: a new walk after each gap.
  std::vector<int> walk(scans.size(), 0);
  for (size_t i = 1; i < scans.size(); ++i)
    walk[i] = walk[i - 1] + (scans[i].t - scans[i - 1].t > o.walk_gap_s ? 1 : 0);
  std::vector<double> model_d2, wknn_d2;
  for (int fold = 0; fold < 2; ++fold) {
    ApMapper mapper(mapper_options);
    RadioMap radio(radio_options);
    for (size_t i = 0; i < scans.size(); ++i) {
      if (walk[i] % 2 == fold) continue;  // the other fold maps
      for (const auto& r : scans[i].strong) mapper.add(r.ap, scans[i].pose, r.rssi_dbm);
      if (!scans[i].fingerprint.empty())
        radio.add(Fingerprint{scans[i].t, scans[i].pose, scans[i].fingerprint});
    }
    mapper.update(/*force=*/true);
    Tracker tracker(tracker_options);
    for (size_t i = 0; i < scans.size(); ++i) {
      if (walk[i] % 2 != fold) continue;
      tracker.reset();
      const TrackResult r = tracker.locate(scans[i].strong, mapper.aps(), scans[i].t);
      if (r.ok && r.min_eigenvalue >= o.min_eigenvalue) {
        const Eigen::Vector2d e = r.position - scans[i].pose;
        model_d2.push_back(e.dot(r.information * e));
      }
      if (radio.entries().empty() || scans[i].fingerprint.empty()) continue;
      const auto nb = radio.neighbours(scans[i].fingerprint);
      if (nb.empty()) continue;
      const Eigen::Vector2d w = radio.weighted_mean(nb);
      const Eigen::Matrix2d cov = radio.weighted_covariance(nb, w) +
                                  o.wknn_floor_m * o.wknn_floor_m * Eigen::Matrix2d::Identity();
      if (!(cov.determinant() > 0)) continue;
      const Eigen::Vector2d e = w - scans[i].pose;
      wknn_d2.push_back(e.dot(cov.inverse() * e));
    }
  }
  FixInflation f;
  f.model_fixes = model_d2.size();
  f.wknn_fixes = wknn_d2.size();
  if (!model_d2.empty()) f.model = std::max(1.0, median(model_d2) / kChi2MedianDof2);
  if (!wknn_d2.empty()) f.wknn = std::max(1.0, median(wknn_d2) / kChi2MedianDof2);
  return f;
}

}  // namespace wisp::wifi
