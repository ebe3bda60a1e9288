#include "accessibility.hpp"

#include <algorithm>
#include <cmath>

namespace wisp::pf {

Accessibility::Accessibility(std::vector<WallSegment> walls, const Eigen::Vector2d& lo,
                             const Eigen::Vector2d& hi, double cell_m)
    : bounded_(true), lo_(lo), hi_(hi), walls_(std::move(walls)), cell_m_(cell_m) {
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
  std::uniform_real_distribution<double> ux(lo_.x(), hi_.x()), uy(lo_.y(), hi_.y());
  const double x = ux(rng);
  return {x, uy(rng)};
}

}  // namespace wisp::pf
