#pragma once
// Where a walker can stand on a floor plan: inside the floor's outline and outside every
// obstacle (a shop, a void). A wall plan alone cannot say which side of a wall is floor; a
// plan that knows its polygons can (ILC's geojson_map.json: the first feature is the outline,
// the others are shops). An area with no polygons is everywhere (the caller's box decides).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace wisp {

/// A closed polygon, its last point joined to its first; an even-odd set of rings (holes).
struct PolygonRings {
  std::vector<std::vector<Eigen::Vector2d>> rings;
  /// True inside by the even-odd rule over all rings (a ring inside another is a hole).
  bool contains(const Eigen::Vector2d& p) const;
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();  ///< their box
};

class WalkableArea {
 public:
  /// Everywhere.
  WalkableArea() = default;
  /// Inside one of `outlines` and outside all `obstacles`.
  WalkableArea(std::vector<PolygonRings> outlines, std::vector<PolygonRings> obstacles);

  /// False for the default area (no polygons: everywhere is walkable).
  bool bounded() const { return !outlines_.empty(); }
  bool contains(const Eigen::Vector2d& p) const;
  size_t obstacle_count() const { return obstacles_.size(); }

 private:
  std::vector<PolygonRings> outlines_, obstacles_;
};

/// The walkable area of a floor-plan file as `load_floor_plan` reads it: for ILC's
/// geojson_map.json the first feature's polygon less the others' (mapped into metres as the
/// walls are); for a YAML plan, everywhere. DataError naming the file on a malformed one.
WalkableArea load_walkable_area(const std::string& path);

}  // namespace wisp
