#pragma once
// The floor plan as an accessibility map: where a walker can be (a box, the building's
// extent) and the walls a step must not cross (FloorPlan's wall index finds the walls near a
// step).
#include <Eigen/Core>
#include <random>
#include <vector>

#include "wisp/floor_plan.hpp"
#include "wisp/walkable_area.hpp"

namespace wisp::pf {

class Accessibility {
 public:
  /// No plan: everywhere is accessible and nothing is a wall.
  Accessibility() = default;
  /// Walls, and the box [lo, hi] a walker stays in; `cell_m` is the grid's cell size.
  Accessibility(std::vector<WallSegment> walls, const Eigen::Vector2d& lo,
                const Eigen::Vector2d& hi);
  /// The same, starts drawn only where `area` is walkable (e.g. a mall's corridors, not its
  /// shops): `walkable_m2` is then the area's size, measured on a 0.5 m lattice of the box.
  Accessibility(std::vector<WallSegment> walls, const Eigen::Vector2d& lo,
                const Eigen::Vector2d& hi, WalkableArea area);

  bool bounded() const { return bounded_; }
  const Eigen::Vector2d& lo() const { return lo_; }
  const Eigen::Vector2d& hi() const { return hi_; }
  size_t wall_count() const { return walls_.walls().size(); }
  bool inside(double x, double y) const {
    return !bounded_ || (x >= lo_.x() && x <= hi_.x() && y >= lo_.y() && y <= hi_.y());
  }
  /// True when the straight step a -> b crosses a wall or leaves the box.
  bool blocked(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// A point drawn uniformly from the walkable part of the box (the box when the area has
  /// no polygons).
  Eigen::Vector2d sample(std::mt19937_64& rng) const;
  /// The walkable part of the box, m² (0: nowhere to stand).
  double walkable_m2() const { return walkable_m2_; }

 private:
  bool bounded_ = false;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero(), hi_ = Eigen::Vector2d::Zero();
  FloorPlan walls_;
  WalkableArea area_;
  double walkable_m2_ = 0;
  std::vector<Eigen::Vector2d> walkable_lattice_;  ///< walkable lattice points, for sample()
  double lattice_m_ = 0.5;
};

}  // namespace wisp::pf
