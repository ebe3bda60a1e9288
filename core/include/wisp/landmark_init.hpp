#pragma once
// When and where a new landmark (range beacon, AP) enters an estimator (the graph backend, the
// EKF, any third-party backend): its first readings are
// buffered until they fix it, then trilaterate() gives the initial position.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "wisp/residuals/rssi.hpp"

namespace wisp {

struct LandmarkInitOptions {
  int dim = 2;
  int min_observations = 5;  ///< at least dim + 1 are used regardless
  double min_baseline_m = 1.0;
  /// Standard deviation of the reading positions across their main direction: from positions
  /// on a line a landmark and its mirror image fit the ranges equally well.
  double min_spread_m = 1.0;
  double max_dop = 3.0;   ///< position σ / range σ accepted from trilateration
  int max_buffered = 50;  ///< force a best-effort position at this many (0: never)
  // RSSI -> range (Rssi readings only).
  PathLoss path_loss{};
  double min_distance_m = 0.5;
  double height_m = 0.0;  ///< 2-D: AP height above the receiver
};

/// One buffered reading: where it was taken from (current estimate), and the value.
struct BufferedReading {
  Eigen::Vector3d position;
  double value;  ///< range (m) or RSSI (dBm)
  double sigma;  ///< m or dB
};

struct LandmarkInit {
  Eigen::Vector3d position;
  bool forced = false;  ///< geometry never became good enough; best-effort position
  /// Trilateration covariance of the position (anchors taken as exact); valid when !forced.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// The distance in the landmark's dimension (horizontal in 2-D) at which the path-loss model
/// predicts `rssi_dbm`, and its standard deviation from the shadowing sigma (first order).
void rssi_to_range(double rssi_dbm, double sigma_db, const LandmarkInitOptions& options,
                   double* range_m, double* sigma_m);

/// The horizontal spread of reading positions: their mean, their main direction (unit) and
/// their standard deviation across it (what LandmarkInitOptions::min_spread_m bounds).
struct PlanarSpread {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  double across_m = 0;
};
PlanarSpread planar_spread(const std::vector<BufferedReading>& readings);

/// The initial position when the buffered readings fix the landmark, nullopt to keep waiting.
std::optional<LandmarkInit> initialise_landmark(const std::vector<BufferedReading>& readings,
                                                bool rssi, const LandmarkInitOptions& options);

}  // namespace wisp
