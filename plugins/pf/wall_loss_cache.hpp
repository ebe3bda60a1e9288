#pragma once
// The multi-wall loss between each known AP and the cells of a grid over the floor, computed
// the first time a particle stands in a cell and kept: a particle's wall loss is its cell's.
// (A straight line through the plan's walls costs a test per wall; the same AP and cell recur
// at every scan.) Filled serially before a scan is weighed, read concurrently while it is.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "wisp/floor_plan.hpp"

namespace wisp::pf {

class WallLossCache {
 public:
  WallLossCache() = default;
  /// `plan`: walls with losses; the grid covers [lo, hi] in cells of `cell_m`.
  WallLossCache(const FloorPlan* plan, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                double cell_m)
      : plan_(plan), lo_(lo), cell_m_(cell_m),
        nx_(std::max(1, int(std::ceil((hi.x() - lo.x()) / cell_m)))),
        ny_(std::max(1, int(std::ceil((hi.y() - lo.y()) / cell_m)))) {}

  bool enabled() const { return plan_ != nullptr; }
  /// Computes the loss of AP `ap` (at `position`) to the cell of (x, y) unless known.
  void fill(size_t ap, const Eigen::Vector2d& position, double x, double y) {
    if (ap >= grids_.size()) grids_.resize(ap + 1);
    std::vector<float>& g = grids_[ap];
    if (g.empty()) g.assign(size_t(nx_) * size_t(ny_), NAN);
    const size_t c = cell(x, y);
    if (std::isnan(g[c])) g[c] = float(plan_->loss_db(position, centre(c)));
  }
  /// The loss of a filled cell, dB.
  double loss(size_t ap, double x, double y) const { return grids_[ap][cell(x, y)]; }

 private:
  size_t cell(double x, double y) const {
    const int ix = std::clamp(int(std::floor((x - lo_.x()) / cell_m_)), 0, nx_ - 1);
    const int iy = std::clamp(int(std::floor((y - lo_.y()) / cell_m_)), 0, ny_ - 1);
    return size_t(iy) * size_t(nx_) + size_t(ix);
  }
  Eigen::Vector2d centre(size_t c) const {
    return lo_ + cell_m_ * Eigen::Vector2d(double(c % size_t(nx_)) + 0.5, double(c / size_t(nx_)) + 0.5);
  }

  const FloorPlan* plan_ = nullptr;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  double cell_m_ = 0.5;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<float>> grids_;  ///< per AP, lazily allocated
};

}  // namespace wisp::pf
