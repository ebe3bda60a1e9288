#include "accessibility.hpp"

#include <algorithm>
#include <cmath>

namespace wisp::pf {

Accessibility::Accessibility(std::vector<WallSegment> walls, const Eigen::Vector2d& lo,
                             const Eigen::Vector2d& hi, WalkableArea area, double cell_m)
    : Accessibility(std::move(walls), lo, hi, cell_m) {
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
                             const Eigen::Vector2d& hi, double cell_m)
    : bounded_(true), lo_(lo), hi_(hi), walls_(std::move(walls)), cell_m_(cell_m),
      walkable_m2_((hi - lo).prod()) {
  nx_ = std::max(1, int(std::ceil((hi_.x() - lo_.x()) / cell_m_)));
  ny_ = std::max(1, int(std::ceil((hi_.y() - lo_.y()) / cell_m_)));
  cells_.resize(size_t(nx_) * size_t(ny_));
  for (size_t w = 0; w < walls_.size(); ++w) {
    const Eigen::Vector2d a = walls_[w].a.cwiseMin(walls_[w].b), b = walls_[w].a.cwiseMax(walls_[w].b);
    const int x0 = std::clamp(int(std::floor((a.x() - lo_.x()) / cell_m_)), 0, nx_ - 1);
    const int x1 = std::clamp(int(std::floor((b.x() - lo_.x()) / cell_m_)), 0, nx_ - 1);
    const int y0 = std::clamp(int(std::floor((a.y() - lo_.y()) / cell_m_)), 0, ny_ - 1);
    const int y1 = std::clamp(int(std::floor((b.y() - lo_.y()) / cell_m_)), 0, ny_ - 1);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) cells_[size_t(iy) * nx_ + ix].push_back(int(w));
  }
}

size_t Accessibility::cell_of(double x, double y) const {
  const int ix = std::clamp(int(std::floor((x - lo_.x()) / cell_m_)), 0, nx_ - 1);
  const int iy = std::clamp(int(std::floor((y - lo_.y()) / cell_m_)), 0, ny_ - 1);
  return size_t(iy) * nx_ + ix;
}

bool Accessibility::blocked(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  if (!bounded_) return false;
  if (!inside(b.x(), b.y())) return true;
  const Eigen::Vector2d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  const size_t c0 = cell_of(lo.x(), lo.y()), c1 = cell_of(hi.x(), hi.y());
  const int x0 = int(c0 % nx_), y0 = int(c0 / nx_), x1 = int(c1 % nx_), y1 = int(c1 / nx_);
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix)
      for (int w : cells_[size_t(iy) * nx_ + ix])
        if (segments_cross(a, b, walls_[w].a, walls_[w].b)) return true;
  return false;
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
