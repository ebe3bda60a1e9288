#include "wisp/landmark_init.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "wisp/trilateration.hpp"

namespace wisp {

void rssi_to_range(double rssi_dbm, double sigma_db, const LandmarkInitOptions& o, double* range_m,
                   double* sigma_m) {
  // RssiResidual's distance is sqrt(|Δ|² + h² + d_min²); invert that for |Δ|.
  const double slant = range_from_rssi(rssi_dbm, o.path_loss);
  const double offset_sq =
      o.min_distance_m * o.min_distance_m + (o.dim == 2 ? o.height_m * o.height_m : 0.0);
  *range_m = std::sqrt(std::max(slant * slant - offset_sq, 0.0));
  // d = d0·10^((P0 − P)/(10η))  =>  ∂d/∂P = −d·ln10/(10η).
  *sigma_m = std::max(slant * std::log(10.0) / (10.0 * o.path_loss.eta) * sigma_db, 1e-3);
}

namespace {

// Standard deviation of the positions along the second principal axis of their planar
// scatter: near 0 when they lie on a line.
PlanarSpread spread_of(const std::vector<Eigen::Vector3d>& points) {
  PlanarSpread out;
  for (const auto& p : points) out.mean += p.head<2>();
  out.mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector2d d = p.head<2>() - out.mean;
    scatter += d * d.transpose();
  }
  scatter /= static_cast<double>(points.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  out.direction = eig.eigenvectors().col(1);
  out.across_m = std::sqrt(std::max(eig.eigenvalues()(0), 0.0));
  return out;
}

}  // namespace

PlanarSpread planar_spread(const std::vector<BufferedReading>& readings) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(readings.size());
  for (const BufferedReading& r : readings) points.push_back(r.position);
  return spread_of(points);
}

std::optional<LandmarkInit> initialise_landmark(const std::vector<BufferedReading>& readings,
                                                bool rssi, const LandmarkInitOptions& o) {
  const size_t n = readings.size();
  if (n < static_cast<size_t>(std::max(o.min_observations, o.dim + 1))) return std::nullopt;

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  std::vector<Eigen::Vector3d> anchors;
  std::vector<double> ranges, sigmas;
  anchors.reserve(n);
  for (const BufferedReading& r : readings) {
    Eigen::Vector3d p = r.position;
    if (o.dim == 2) p.z() = 0;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    anchors.push_back(p);
    double range = r.value, sigma = r.sigma;
    if (rssi) rssi_to_range(r.value, r.sigma, o, &range, &sigma);
    ranges.push_back(range);
    sigmas.push_back(sigma);
  }
  // Even a forced initialisation needs some baseline: from one spot only the range is known.
  if ((hi - lo).norm() < o.min_baseline_m) return std::nullopt;
  const bool forced = o.max_buffered > 0 && n >= static_cast<size_t>(o.max_buffered);
  // The spread is cheap and the trilateration is not: a particle filter asks once per reading
  // and particle.
  const bool spread = spread_of(anchors).across_m >= o.min_spread_m;
  if (!spread && !forced) return std::nullopt;

  const TrilaterationResult tri = trilaterate(anchors, ranges, sigmas, o.dim);
  if (tri.ok && spread) {
    // Dilution of precision: the largest position σ per unit (RMS) range σ.
    double sum_sq = 0;
    for (double s : sigmas) sum_sq += s * s;
    const double rms_sigma = std::sqrt(sum_sq / n);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(tri.covariance);
    const double dop = std::sqrt(std::max(eig.eigenvalues().maxCoeff(), 0.0)) / rms_sigma;
    if (dop <= o.max_dop) return LandmarkInit{tri.position, false, tri.covariance};
  }
  if (!forced) return std::nullopt;
  if (tri.position.allFinite()) return LandmarkInit{tri.position, true};
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& a : anchors) mean += a;
  return LandmarkInit{mean / static_cast<double>(n), true};
}

}  // namespace wisp
