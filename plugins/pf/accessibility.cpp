#include "accessibility.hpp"

#include <algorithm>
#include <cmath>

namespace wisp::pf {

Accessibility::Accessibility(std::vector<WallSegment> walls, const Eigen::Vector2d& lo,
                             const Eigen::Vector2d& hi, WalkableArea area)
    : Accessibility(std::move(walls), lo, hi) {
  area_ = std::move(area);
  if (!area_.bounded()) return;
  // A lattice of the box: its walkable points give the area and seed the draws (a draw is a
  // lattice point jittered within its cell and kept if walkable, so the density is uniform
  // over the walkable area to within a cell at its edges).
  walkable_m2_ = 0;
  for (double y = lo_.y() + lattice_m_ / 2; y < hi_.y(); y += lattice_m_)
    for (double x = lo_.x() + lattice_m_ / 2; x < hi_.x(); x += lattice_m_)
      if (area_.contains({x, y})) walkable_lattice_.emplace_back(x, y);
  walkable_m2_ = double(walkable_lattice_.size()) * lattice_m_ * lattice_m_;
}

Accessibility::Accessibility(std::vector<WallSegment> walls, const Eigen::Vector2d& lo,
                             const Eigen::Vector2d& hi)
    : bounded_(true), lo_(lo), hi_(hi), walls_(std::move(walls), 0.0),
      walkable_m2_((hi - lo).prod()) {}

bool Accessibility::blocked(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  if (!bounded_) return false;
  return !inside(b.x(), b.y()) || walls_.crosses_any(a, b);
}

Eigen::Vector2d Accessibility::sample(std::mt19937_64& rng) const {
  if (!walkable_lattice_.empty()) {
    std::uniform_int_distribution<size_t> pick(0, walkable_lattice_.size() - 1);
    std::uniform_real_distribution<double> jitter(-lattice_m_ / 2, lattice_m_ / 2);
    for (int tries = 0; tries < 64; ++tries) {
      const Eigen::Vector2d c = walkable_lattice_[pick(rng)];
      const Eigen::Vector2d p(c.x() + jitter(rng), c.y() + jitter(rng));
      if (area_.contains(p)) return p;
    }
    return walkable_lattice_[pick(rng)];
  }
  std::uniform_real_distribution<double> ux(lo_.x(), hi_.x()), uy(lo_.y(), hi_.y());
  const double x = ux(rng);
  return {x, uy(rng)};
}

}  // namespace wisp::pf
