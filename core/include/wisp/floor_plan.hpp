#pragma once
// A floor plan for radio propagation: wall segments, each with the attenuation of one
// crossing. The multi-wall (Motley–Keenan) model subtracts the losses of the walls that the
// straight line between an AP and a receiver crosses from the log-distance prediction. The
// simulator draws its WiFi through such a plan, and wifi_rssi can model it from the same file.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wisp/config.hpp"

namespace wisp {

struct WallSegment {
  Eigen::Vector2d a, b;
  double loss_db = -1;  ///< attenuation of one crossing; < 0: the plan's default
};

/// True when segments p-p2 and q-q2 properly intersect (a segment touching q-q2 at q counts,
/// at q2 does not, so a line through a polyline's joint crosses it once).
bool segments_cross(const Eigen::Vector2d& p, const Eigen::Vector2d& p2,
                    const Eigen::Vector2d& q, const Eigen::Vector2d& q2);

class FloorPlan {
 public:
  FloorPlan() = default;
  FloorPlan(std::vector<WallSegment> walls, double default_loss_db);
  /// Summed loss of the walls the segment a-b crosses, dB; `count` gets how many, and
  /// `default_count` how many of them lose the plan's default (they give no loss of their own).
  double loss_db(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int* count = nullptr,
                 int* default_count = nullptr) const;
  /// Loss of one crossing of a wall without its own loss.
  double default_loss_db() const { return default_loss_db_; }
  /// The same plan (walls, index) with another default loss.
  FloorPlan with_default_loss_db(double loss_db) const {
    FloorPlan p = *this;
    p.default_loss_db_ = loss_db;
    return p;
  }
  const std::vector<WallSegment>& walls() const { return walls_; }
  /// True when the segment a-b crosses any wall (as loss_db's count > 0, stopping at the first).
  bool crosses_any(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// Indices of the walls the segment a-b may cross (those in the grid cells it passes), in
  /// ascending order; every wall when the plan is small enough not to be indexed.
  void candidate_walls(const Eigen::Vector2d& a, const Eigen::Vector2d& b, std::vector<int>* out) const;
  bool empty() const { return walls_.empty(); }
  /// Corners of the box around every wall (zero for an empty plan).
  const Eigen::Vector2d& lo() const { return lo_; }
  const Eigen::Vector2d& hi() const { return hi_; }

 private:
  std::vector<WallSegment> walls_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero(), hi_ = Eigen::Vector2d::Zero();  // walls' box
  double default_loss_db_ = 0;
  // A uniform grid over the box: each cell lists the walls whose box touches it, so a segment
  // tests only the walls along it (a mall's thousand walls, a few dozen on a line). Empty for
  // small plans, where testing every wall is faster.
  double cell_m_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;
};

/// The polyline under `key`: a list of at least two [x, y] points; ConfigError naming the
/// file and line of a malformed point.
std::vector<Eigen::Vector2d> points_of(const Config& c, const std::string& key);

/// Reads the `walls:` list of a YAML file (the simulator's world files are such files; other
/// keys are ignored): each item {points: [[x, y], ...], closed: bool, loss_db: dB}. Walls
/// without a loss_db (or with a negative one) get `default_loss_db`. Throws ConfigError with
/// file:line on a missing or malformed file or item. A `.json`/`.geojson` file is read as
/// ILC's geojson_map.json instead: every polygon ring (outline, shops, voids) becomes walls,
/// longitude/latitude mapped from their bounding box onto the width x height of the
/// floor_info.json beside it (DataError naming the file on a malformed one).
FloorPlan load_floor_plan(const std::string& path, double default_loss_db);

}  // namespace wisp
