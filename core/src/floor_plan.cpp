#include "wisp/floor_plan.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "geojson_floor_plan.hpp"
#include "wisp/error.hpp"

namespace wisp {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

bool segments_cross(const Eigen::Vector2d& p, const Eigen::Vector2d& p2,
                    const Eigen::Vector2d& q, const Eigen::Vector2d& q2) {
  const Eigen::Vector2d r = p2 - p, s = q2 - q;
  const double denom = cross(r, s);
  if (std::abs(denom) < 1e-12) return false;
  const double t = cross(q - p, s) / denom;
  const double u = cross(q - p, r) / denom;
  return t > 0 && t < 1 && u >= 0 && u < 1;
}

FloorPlan::FloorPlan(std::vector<WallSegment> walls, double default_loss_db)
    : walls_(std::move(walls)), default_loss_db_(default_loss_db) {
  if (walls_.empty()) return;
  lo_ = hi_ = walls_.front().a;
  for (const WallSegment& w : walls_) {
    lo_ = lo_.cwiseMin(w.a).cwiseMin(w.b);
    hi_ = hi_.cwiseMax(w.a).cwiseMax(w.b);
  }
}

double FloorPlan::loss_db(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int* count) const {
  double loss = 0;
  int n = 0;
  // A segment wholly beside the plan's box crosses nothing: skip the walls.
  const Eigen::Vector2d slo = a.cwiseMin(b), shi = a.cwiseMax(b);
  const bool outside = (shi.array() < lo_.array()).any() || (slo.array() > hi_.array()).any();
  if (!outside) {
    for (const WallSegment& w : walls_) {
      if (!segments_cross(a, b, w.a, w.b)) continue;
      ++n;
      loss += w.loss_db >= 0 ? w.loss_db : default_loss_db_;
    }
  }
  if (count) *count = n;
  return loss;
}

std::vector<Eigen::Vector2d> points_of(const Config& c, const std::string& key) {
  std::vector<Eigen::Vector2d> out;
  for (const Config& item : c.items(key)) {
    const ConfigNode* n = item.node();
    if (!n || !n->is_sequence() || n->items.size() != 2)
      throw ConfigError(item.where().str() + ": " + item.path() + ": expected a point [x, y]");
    double v[2];
    for (int k = 0; k < 2; ++k) {
      try {
        size_t used = 0;
        v[k] = std::stod(n->items[k].scalar, &used);
        if (used != n->items[k].scalar.size() || !std::isfinite(v[k])) throw std::exception();
      } catch (const std::exception&) {
        throw ConfigError(item.where().str() + ": " + item.path() +
                          ": expected a point [x, y] of two numbers");
      }
    }
    out.emplace_back(v[0], v[1]);
  }
  if (out.size() < 2) c.fail(key, "expected at least 2 points, found " + std::to_string(out.size()));
  return out;
}

FloorPlan load_floor_plan(const std::string& path, double default_loss_db) {
  const std::filesystem::path p(path);
  if (p.extension() == ".json" || p.extension() == ".geojson")
    return load_geojson_floor_plan(path, (p.parent_path() / "floor_info.json").string(),
                                   default_loss_db);
  ConfigNode tree = load_config_file(path);
  if (!tree.is_map()) throw ConfigError(tree.location.str() + ": " + path + ": expected a map with walls:");
  auto root = std::make_shared<const ConfigNode>(std::move(tree));
  const Config plan(root, root.get(), path, 0);
  if (!plan.has("walls")) plan.fail("walls", "a floor plan needs a walls: list");
  std::vector<WallSegment> walls;
  for (const Config& wc : plan.items("walls")) {
    auto pts = points_of(wc, "points");
    if (wc.has("closed") && wc.get_bool("closed")) pts.push_back(pts.front());
    const double loss = wc.has("loss_db") ? wc.get_double("loss_db") : -1.0;
    if (!std::isfinite(loss) || loss > 100) wc.fail("loss_db", "expected a loss in [0, 100] dB (or -1)");
    for (size_t k = 0; k + 1 < pts.size(); ++k)
      if ((pts[k + 1] - pts[k]).norm() >= 1e-9) walls.push_back({pts[k], pts[k + 1], loss});
  }
  return FloorPlan(std::move(walls), default_loss_db);
}

}  // namespace wisp
