#include "radio.hpp"

#include <algorithm>
#include <cmath>

#include "wisp/residuals/rssi.hpp"

namespace wisp::sim {

RadioModel::RadioModel(const World& world, const RadioOptions& options, uint64_t seed)
    : world_(world), options_(options) {
  std::vector<WallSegment> walls;
  for (const Wall& w : world.walls) walls.push_back({w.a, w.b, w.loss_db});
  walls_ = FloorPlan(std::move(walls), options.wall_loss_db);
  std::mt19937_64 rng(seed);
  fields_.reserve(world.aps.size());
  for (size_t i = 0; i < world.aps.size(); ++i)
    fields_.emplace_back(options.shadowing_sigma_db, options.correlation_m, 64, rng);
}

double RadioModel::wall_loss_db(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                int* count) const {
  return walls_.loss_db(a, b, count);
}

double RadioModel::mean_dbm(size_t i, const Eigen::Vector2d& p) const {
  const AccessPoint& ap = world_.aps[i];
  const Eigen::Vector2d ap_xy = ap.position.head<2>();
  const double dz = ap.position.z() - options_.antenna_height_m;
  // Never closer than 0.1 d0: the log model has no meaning at the antenna.
  const double d = std::max(std::sqrt((ap_xy - p).squaredNorm() + dz * dz), 0.1 * options_.d0_m);
  double dbm = path_loss_dbm(ap.p0_dbm, ap.eta, d, options_.d0_m);
  dbm -= walls_.loss_db(ap_xy, p);
  return dbm + fields_[i].at(p);
}

WifiScan RadioModel::scan(const Eigen::Vector2d& p, double age_s, std::mt19937_64& rng) const {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  WifiScan scan;
  for (size_t i = 0; i < world_.aps.size(); ++i) {
    // Draw both numbers for every AP, heard or not: one AP's fate does not shift the others'.
    const double noise = gauss(rng);
    const bool dropped = u01(rng) < options_.reading_drop;
    const double rssi = std::round(mean_dbm(i, p) + options_.noise_sigma_db * noise);
    if (dropped || rssi < options_.floor_dbm) continue;
    const AccessPoint& ap = world_.aps[i];
    scan.readings.push_back({ap.bssid, ap.ssid, rssi, ap.frequency_mhz, age_s});
  }
  return scan;
}

}  // namespace wisp::sim
