#pragma once
// The simulated radio: what a WiFi scanner at a given position hears. Log-distance path loss
// per AP (its own P(d0) and η), attenuation per wall crossed, a correlated shadowing field per
// AP, white measurement noise, quantisation to whole dBm and a detection floor. Deliberately
// richer than the estimator's model (walls, shadowing), so a perfect fit is not free.
#include <optional>
#include <random>
#include <vector>

#include "shadowing_field.hpp"
#include "wisp/floor_plan.hpp"
#include "wisp/sample.hpp"
#include "world.hpp"

namespace wisp::sim {

struct RadioOptions {
  double wall_loss_db = 3.0;        ///< per wall crossed (a wall's own loss_db wins)
  double shadowing_sigma_db = 4.0;  ///< std of the shadowing field
  double correlation_m = 3.0;       ///< its correlation length
  double noise_sigma_db = 2.0;      ///< white noise of one reading
  double floor_dbm = -95.0;         ///< weaker readings are not reported
  double antenna_height_m = 0.5;    ///< receiver height above the floor
  double reading_drop = 0.0;        ///< probability an audible AP is missing from a scan
  double d0_m = 1.0;                ///< reference distance of P(d0)
};

class RadioModel {
 public:
  RadioModel(const World& world, const RadioOptions& options, uint64_t seed);
  /// Mean received power from AP `i` at plan position p: path loss, walls and shadowing, no
  /// white noise, not quantised.
  double mean_dbm(size_t i, const Eigen::Vector2d& p) const;
  /// One scan at p: every AP heard above the floor, in AP order, with `age_s` set.
  WifiScan scan(const Eigen::Vector2d& p, double age_s, std::mt19937_64& rng) const;
  /// Number of walls the straight line a-b crosses (and their summed loss, dB).
  double wall_loss_db(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int* count) const;

 private:
  const World& world_;
  RadioOptions options_;
  FloorPlan walls_;  // the world's walls with their radio losses
  std::vector<ShadowingField> fields_;
};

}  // namespace wisp::sim
