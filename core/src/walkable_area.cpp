#include "wisp/walkable_area.hpp"

#include <filesystem>

#include "geojson_floor_plan.hpp"

namespace wisp {

bool PolygonRings::contains(const Eigen::Vector2d& p) const {
  if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) return false;
  bool inside = false;
  for (const auto& r : rings) {
    const size_t n = r.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
      const Eigen::Vector2d &a = r[i], &b = r[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
        inside = !inside;
    }
  }
  return inside;
}

namespace {

PolygonRings with_box(std::vector<std::vector<Eigen::Vector2d>> rings) {
  PolygonRings p;
  p.rings = std::move(rings);
  bool first = true;
  for (const auto& r : p.rings)
    for (const auto& q : r) {
      p.lo = first ? q : p.lo.cwiseMin(q);
      p.hi = first ? q : p.hi.cwiseMax(q);
      first = false;
    }
  return p;
}

}  // namespace

WalkableArea::WalkableArea(std::vector<PolygonRings> outlines, std::vector<PolygonRings> obstacles)
    : outlines_(std::move(outlines)), obstacles_(std::move(obstacles)) {}

bool WalkableArea::contains(const Eigen::Vector2d& p) const {
  if (!bounded()) return true;
  bool in = false;
  for (const PolygonRings& o : outlines_) in = in || o.contains(p);
  if (!in) return false;
  for (const PolygonRings& o : obstacles_)
    if (o.contains(p)) return false;
  return true;
}

WalkableArea load_walkable_area(const std::string& path) {
  const std::filesystem::path p(path);
  if (p.extension() != ".json" && p.extension() != ".geojson") return WalkableArea();
  auto features = load_geojson_features(path, (p.parent_path() / "floor_info.json").string());
  if (features.empty()) return WalkableArea();
  std::vector<PolygonRings> outline, obstacles;
  outline.push_back(with_box(std::move(features.front())));
  for (size_t i = 1; i < features.size(); ++i) obstacles.push_back(with_box(std::move(features[i])));
  return WalkableArea(std::move(outline), std::move(obstacles));
}

}  // namespace wisp
