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
  // Below this many walls testing every one is faster than walking the grid (bench_pf_speed's
  // rows with radio walls, on its 40-wall plan).
  constexpr size_t kIndexFrom = 64;
  if (walls_.size() < kIndexFrom) return;
  // About one wall a cell on average (a speed choice: the crossings found are the same).
  const Eigen::Vector2d extent = (hi_ - lo_).cwiseMax(1e-3);
  cell_m_ = std::max(std::sqrt(extent.prod() / double(walls_.size())), 1e-3 * extent.maxCoeff());
  nx_ = std::max(1, int(std::ceil(extent.x() / cell_m_)));
  ny_ = std::max(1, int(std::ceil(extent.y() / cell_m_)));
  cells_.resize(size_t(nx_) * size_t(ny_));
  const double pad = 1e-9 * extent.maxCoeff();  // a wall on a cell's edge joins both cells
  for (size_t w = 0; w < walls_.size(); ++w) {
    const Eigen::Vector2d a = walls_[w].a.cwiseMin(walls_[w].b).array() - pad;
    const Eigen::Vector2d b = walls_[w].a.cwiseMax(walls_[w].b).array() + pad;
    const int x0 = std::clamp(int(std::floor((a.x() - lo_.x()) / cell_m_)), 0, nx_ - 1);
    const int x1 = std::clamp(int(std::floor((b.x() - lo_.x()) / cell_m_)), 0, nx_ - 1);
    const int y0 = std::clamp(int(std::floor((a.y() - lo_.y()) / cell_m_)), 0, ny_ - 1);
    const int y1 = std::clamp(int(std::floor((b.y() - lo_.y()) / cell_m_)), 0, ny_ - 1);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) cells_[size_t(iy) * nx_ + ix].push_back(int(w));
  }
}

void FloorPlan::candidate_walls(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                std::vector<int>* out) const {
  out->clear();
  if (cells_.empty()) {
    for (size_t w = 0; w < walls_.size(); ++w) out->push_back(int(w));
    return;
  }
  // The part of a-b inside the box (a wall lies nowhere else), a + t (b - a) for t in [t0, t1].
  const Eigen::Vector2d d = b - a;
  double t0 = 0, t1 = 1;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0) {
      if (a[k] < lo_[k] || a[k] > hi_[k]) return;
      continue;
    }
    double u = (lo_[k] - a[k]) / d[k], v = (hi_[k] - a[k]) / d[k];
    if (u > v) std::swap(u, v);
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
  }
  if (t0 > t1) return;
  // The cells the segment passes, in order (Amanatides and Woo's traversal).
  const Eigen::Vector2d p = a + t0 * d;
  int cell[2] = {std::clamp(int(std::floor((p.x() - lo_.x()) / cell_m_)), 0, nx_ - 1),
                 std::clamp(int(std::floor((p.y() - lo_.y()) / cell_m_)), 0, ny_ - 1)};
  const int last[2] = {nx_ - 1, ny_ - 1};
  int step[2];
  double t_next[2], t_delta[2];
  for (int k = 0; k < 2; ++k) {
    step[k] = d[k] > 0 ? 1 : -1;
    if (d[k] == 0) {
      t_next[k] = t_delta[k] = INFINITY;
      continue;
    }
    const double edge = lo_[k] + (cell[k] + (d[k] > 0 ? 1 : 0)) * cell_m_;
    t_next[k] = (edge - a[k]) / d[k];
    t_delta[k] = cell_m_ / std::abs(d[k]);
  }
  for (;;) {
    const auto& in = cells_[size_t(cell[1]) * nx_ + cell[0]];
    out->insert(out->end(), in.begin(), in.end());
    const int k = t_next[0] < t_next[1] ? 0 : 1;
    if (!(t_next[k] <= t1)) break;
    cell[k] += step[k];
    if (cell[k] < 0 || cell[k] > last[k]) break;
    t_next[k] += t_delta[k];
  }
  std::sort(out->begin(), out->end());
  out->erase(std::unique(out->begin(), out->end()), out->end());
}

bool FloorPlan::crosses_any(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const Eigen::Vector2d slo = a.cwiseMin(b), shi = a.cwiseMax(b);
  if ((shi.array() < lo_.array()).any() || (slo.array() > hi_.array()).any()) return false;
  thread_local std::vector<int> candidates;
  candidate_walls(a, b, &candidates);
  for (int i : candidates)
    if (segments_cross(a, b, walls_[size_t(i)].a, walls_[size_t(i)].b)) return true;
  return false;
}

double FloorPlan::loss_db(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int* count,
                          int* default_count) const {
  double loss = 0;
  int n = 0, n_default = 0;
  // A segment wholly beside the plan's box crosses nothing: skip the walls.
  const Eigen::Vector2d slo = a.cwiseMin(b), shi = a.cwiseMax(b);
  const bool outside = (shi.array() < lo_.array()).any() || (slo.array() > hi_.array()).any();
  if (!outside) {
    // In the walls' own order, so the sum is the same bit for bit as over every wall.
    thread_local std::vector<int> candidates;
    candidate_walls(a, b, &candidates);
    for (int i : candidates) {
      const WallSegment& w = walls_[size_t(i)];
      if (!segments_cross(a, b, w.a, w.b)) continue;
      ++n;
      n_default += w.loss_db >= 0 ? 0 : 1;
      loss += w.loss_db >= 0 ? w.loss_db : default_loss_db_;
    }
  }
  if (count) *count = n;
  if (default_count) *default_count = n_default;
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
