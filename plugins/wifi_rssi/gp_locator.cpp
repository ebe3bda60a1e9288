#include "gp_locator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wisp::wifi {

Eigen::Vector2d GpLocator::centre(int i, int j) const {
  return lo_ + options_.grid_m * Eigen::Vector2d(i + 0.5, j + 0.5);
}

GpLocator::GpLocator(const GpRadioMap& map, const ApMapper& mapper, GpLocatorOptions options,
                     const std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& floor_box)
    : map_(map), options_(std::move(options)) {
  if (!(options_.grid_m > 0)) options_.grid_m = map_.hyperparameters().length_m / 4.0;
  if (!set_grid(mapper, floor_box)) return;
  if (options_.walked_radius_m > 0) allow_walked_cells(mapper);
  if (options_.walkable && options_.walkable->bounded()) keep_walkable_cells();
  build_tables(mapper);
}

bool GpLocator::set_grid(const ApMapper& mapper,
                         const std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& floor_box) {
  // The mapped area: every reading's position, grown by the margin, within the floor.
  lo_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  hi_ = -lo_;
  for (const auto& [id, ap] : mapper.aps())
    for (const auto& r : mapper.readings_of(id)) {
      lo_ = lo_.cwiseMin(Eigen::Vector2d(r.x, r.y));
      hi_ = hi_.cwiseMax(Eigen::Vector2d(r.x, r.y));
    }
  if (!lo_.allFinite()) {
    lo_ = hi_ = Eigen::Vector2d::Zero();
    return false;
  }
  lo_.array() -= options_.domain_margin_m;
  hi_.array() += options_.domain_margin_m;
  if (floor_box && (floor_box->second.array() > floor_box->first.array()).all()) {
    lo_ = lo_.cwiseMax(floor_box->first);
    hi_ = hi_.cwiseMin(floor_box->second);
    hi_ = hi_.cwiseMax(lo_);
  }
  const double g = options_.grid_m;
  cells_x_ = std::max(1, static_cast<int>(std::ceil((hi_.x() - lo_.x()) / g)));
  cells_y_ = std::max(1, static_cast<int>(std::ceil((hi_.y() - lo_.y()) / g)));
  return true;
}

void GpLocator::allow_walked_cells(const ApMapper& mapper) {
  const double g = options_.grid_m;
  allowed_.assign(static_cast<size_t>(cells_x_) * cells_y_, 0);
  const int reach = static_cast<int>(std::ceil(options_.walked_radius_m / g));
  const double r2 = options_.walked_radius_m * options_.walked_radius_m;
  for (const auto& [id, ap] : mapper.aps())
    for (const auto& rd : mapper.readings_of(id)) {
      const int ci = static_cast<int>(std::floor((rd.x - lo_.x()) / g));
      const int cj = static_cast<int>(std::floor((rd.y - lo_.y()) / g));
      for (int i = std::max(0, ci - reach); i <= std::min(cells_x_ - 1, ci + reach); ++i)
        for (int j = std::max(0, cj - reach); j <= std::min(cells_y_ - 1, cj + reach); ++j)
          if ((centre(i, j) - Eigen::Vector2d(rd.x, rd.y)).squaredNorm() <= r2)
            allowed_[static_cast<size_t>(i) * cells_y_ + j] = 1;
    }
}

void GpLocator::keep_walkable_cells() {
  const double g = options_.grid_m;
  // A corridor narrower than a cell may miss its centre: any of 3 x 3 points will do.
  if (allowed_.empty()) allowed_.assign(static_cast<size_t>(cells_x_) * cells_y_, 1);
  for (int i = 0; i < cells_x_; ++i)
    for (int j = 0; j < cells_y_; ++j) {
      char& a = allowed_[static_cast<size_t>(i) * cells_y_ + j];
      if (!a) continue;
      bool walkable = false;
      for (int u = 0; u < 3 && !walkable; ++u)
        for (int v = 0; v < 3 && !walkable; ++v)
          walkable = options_.walkable->contains(
              lo_ + g * Eigen::Vector2d(i + (2 * u + 1) / 6.0, j + (2 * v + 1) / 6.0));
      a = walkable ? 1 : 0;
    }
}

void GpLocator::build_tables(const ApMapper& mapper) {
  const double g = options_.grid_m;
  for (const auto& [id, ap] : mapper.aps()) {
    if (!map_.has_gp(id)) continue;
    Eigen::Vector2d a, b;
    map_.support(id, map_.reach_m(), &a, &b);
    Table t;
    t.i0 = std::clamp(static_cast<int>(std::floor((a.x() - lo_.x()) / g)), 0, cells_x_);
    t.j0 = std::clamp(static_cast<int>(std::floor((a.y() - lo_.y()) / g)), 0, cells_y_);
    t.ni = std::clamp(static_cast<int>(std::ceil((b.x() - lo_.x()) / g)), 0, cells_x_) - t.i0;
    t.nj = std::clamp(static_cast<int>(std::ceil((b.y() - lo_.y()) / g)), 0, cells_y_) - t.j0;
    t.prior_inv_variance = 1.0 / map_.prior_variance_db2();
    t.prior_half_log_variance = 0.5 * std::log(map_.prior_variance_db2());
    t.fit = &map_.fit(id);
    if (t.ni > 0 && t.nj > 0) {
      Eigen::MatrixX2d points(static_cast<Eigen::Index>(t.ni) * t.nj, 2);
      for (int i = 0; i < t.ni; ++i)
        for (int j = 0; j < t.nj; ++j)
          points.row(static_cast<Eigen::Index>(i) * t.nj + j) = centre(t.i0 + i, t.j0 + j).transpose();
      Eigen::VectorXd mean, variance;
      map_.predict(id, points, &mean, &variance);
      t.mean.assign(mean.data(), mean.data() + mean.size());
      t.inv_variance.resize(mean.size());
      t.half_log_variance.resize(mean.size());
      for (Eigen::Index k = 0; k < variance.size(); ++k) {
        t.inv_variance[static_cast<size_t>(k)] = static_cast<float>(1.0 / variance(k));
        t.half_log_variance[static_cast<size_t>(k)] = static_cast<float>(0.5 * std::log(variance(k)));
      }
    } else {
      t.ni = t.nj = 0;
    }
    tables_.emplace(id, std::move(t));
  }
}

double GpLocator::mean_beyond_table(const Table& t, int i, int j) const {
  const Eigen::Vector2d c = centre(i, j);
  if (!map_.has_walls()) return map_.path_loss_at(*t.fit, c);
  if (t.wall_loss_db.empty())
    t.wall_loss_db.assign(static_cast<size_t>(cells_x_) * cells_y_, std::numeric_limits<float>::quiet_NaN());
  float& loss = t.wall_loss_db[static_cast<size_t>(i) * cells_y_ + j];
  if (std::isnan(loss)) loss = static_cast<float>(map_.wall_loss_db(*t.fit, c));
  return map_.cone_at(*t.fit, c) - loss;
}

ScanLikelihood GpLocator::likelihood(const std::vector<UsableReading>& scan) const {
  ScanLikelihood out;
  out.cell_m = options_.grid_m;
  std::vector<std::pair<const Table*, const UsableReading*>> known;
  for (const auto& r : scan) {
    const auto it = tables_.find(r.ap);
    if (it != tables_.end()) known.emplace_back(&it->second, &r);
  }
  out.aps_used = static_cast<int>(known.size());
  if (out.aps_used < options_.min_aps || tables_.empty()) return out;

  // The region: where the tables of the strongest mapped APs overlap (the scan is strongest
  // first), or their union where they do not.
  int i0 = 0, j0 = 0, i1 = cells_x_, j1 = cells_y_;
  int u0 = cells_x_, v0 = cells_y_, u1 = 0, v1 = 0;
  for (size_t k = 0; k < known.size() && static_cast<int>(k) < options_.region_aps; ++k) {
    const Table& t = *known[k].first;
    if (t.ni == 0) continue;
    i0 = std::max(i0, t.i0);
    j0 = std::max(j0, t.j0);
    i1 = std::min(i1, t.i0 + t.ni);
    j1 = std::min(j1, t.j0 + t.nj);
    u0 = std::min(u0, t.i0);
    v0 = std::min(v0, t.j0);
    u1 = std::max(u1, t.i0 + t.ni);
    v1 = std::max(v1, t.j0 + t.nj);
  }
  if (i1 <= i0 || j1 <= j0) {
    i0 = u0, j0 = v0, i1 = u1, j1 = v1;
  }
  if (i1 <= i0 || j1 <= j0) {  // the strongest APs' readings lie off the grid: all of it
    i0 = j0 = 0;
    i1 = cells_x_;
    j1 = cells_y_;
  }
  const int ni = i1 - i0, nj = j1 - j0;
  out.cells.reserve(static_cast<size_t>(ni) * nj);
  for (int i = i0; i < i1; ++i)
    for (int j = j0; j < j1; ++j) out.cells.push_back(centre(i, j));
  out.log_likelihood.assign(out.cells.size(), 0.0);

  for (const auto& [table, reading] : known) {
    const Table& t = *table;
    const double r = reading->rssi_dbm;
    for (int i = i0; i < i1; ++i) {
      double* ll = out.log_likelihood.data() + static_cast<size_t>(i - i0) * nj;
      const bool in_i = i >= t.i0 && i < t.i0 + t.ni;
      // Cells of this row inside the AP's table, [a, b); beyond it the path-loss fit alone.
      const int a = in_i ? std::clamp(t.j0, j0, j1) : j1;
      const int b = in_i ? std::clamp(t.j0 + t.nj, j0, j1) : j1;
      for (int j = j0; j < j1; ++j) {
        if (j == a && a < b) {
          const size_t row = static_cast<size_t>(i - t.i0) * t.nj;
          for (; j < b; ++j) {
            const size_t k = row + static_cast<size_t>(j - t.j0);
            const double e = r - t.mean[k];
            ll[j - j0] -= 0.5 * e * e * t.inv_variance[k] + t.half_log_variance[k];
          }
          if (j >= j1) break;
        }
        const double e = r - mean_beyond_table(t, i, j);
        ll[j - j0] -= 0.5 * e * e * t.prior_inv_variance + t.prior_half_log_variance;
      }
    }
  }
  if (!allowed_.empty()) {  // keep only the cells a walker can be in
    size_t kept = 0;
    for (int i = i0; i < i1; ++i)
      for (int j = j0; j < j1; ++j) {
        const size_t k = static_cast<size_t>(i - i0) * nj + (j - j0);
        if (!allowed_[static_cast<size_t>(i) * cells_y_ + j]) continue;
        out.cells[kept] = out.cells[k];
        out.log_likelihood[kept] = out.log_likelihood[k];
        ++kept;
      }
    out.cells.resize(kept);
    out.log_likelihood.resize(kept);
  }
  return out;
}

GpFix posterior_fix(const ScanLikelihood& l, double temperature, const GpLocatorOptions& options) {
  GpFix f;
  f.aps_used = l.aps_used;
  if (l.cells.empty()) return f;
  const auto best = std::max_element(l.log_likelihood.begin(), l.log_likelihood.end());
  const double top = *best;
  f.best_cell = l.cells[static_cast<size_t>(best - l.log_likelihood.begin())];
  // The point is the posterior mean of the likelihood as it is (τ = 1); the covariance is the
  // tempered posterior's second moment about that point, so it describes the point's error.
  const auto moments = [&](double tau, const Eigen::Vector2d* about, Eigen::Vector2d* mean,
                           Eigen::Matrix2d* second, double* far) {
    std::vector<double> w(l.cells.size());
    double sum = 0;
    for (size_t k = 0; k < w.size(); ++k) sum += w[k] = std::exp((l.log_likelihood[k] - top) / tau);
    *mean = Eigen::Vector2d::Zero();
    for (size_t k = 0; k < w.size(); ++k) *mean += (w[k] / sum) * l.cells[k];
    const Eigen::Vector2d centre = about ? *about : *mean;
    *second = Eigen::Matrix2d::Zero();
    *far = 0;
    for (size_t k = 0; k < w.size(); ++k) {
      const Eigen::Vector2d d = l.cells[k] - centre;
      *second += (w[k] / sum) * d * d.transpose();
      if ((l.cells[k] - f.best_cell).norm() > options.mode_distance_m) *far += w[k] / sum;
    }
  };
  Eigen::Vector2d mean, tempered_mean;
  Eigen::Matrix2d second;
  double far = 0, tempered_far = 0;
  moments(1.0, nullptr, &mean, &second, &far);
  if (temperature != 1.0) moments(temperature, &mean, &tempered_mean, &second, &tempered_far);
  second += (l.cell_m * l.cell_m / 12.0) * Eigen::Matrix2d::Identity();
  f.position = mean;
  f.covariance = second;
  f.multimodal = far >= options.mode_mass;
  f.ok = mean.allFinite() && second.allFinite();
  return f;
}

}  // namespace wisp::wifi
