#include "wall_loss_estimate.hpp"

#include "error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Dense>

namespace wisp::wifi {
namespace {

struct Reading {
  double residual_db;   ///< RSSI less the fit's cone, plus the walls' own losses
  double crossings;     ///< of walls without a loss of their own
  double log_distance;  ///< log10 of the model's distance to the fitted AP
  double weight = 1;
};

// Each AP's readings, relative to its fit and the walls' own losses, when they differ in
// their crossings (only such an AP says anything about L); their count added to `readings`.
std::vector<std::vector<Reading>> readings_across_walls(const ApMapper& mapper,
                                                        const RssiModelOptions& model,
                                                        const FloorPlan& plan, size_t& readings) {
  std::vector<std::vector<Reading>> aps;
  for (const auto& [id, ap] : mapper.aps()) {
    std::vector<Reading> g;
    double k_lo = 1e300, k_hi = -1e300;
    for (const auto& r : mapper.readings_of(id)) {
      const Eigen::Vector2d at(r.x, r.y);
      int crossings = 0, defaults = 0;
      const double loss = plan.loss_db(ap.position, at, &crossings, &defaults);
      const double own = loss - defaults * plan.default_loss_db();
      g.push_back({r.rssi_dbm - model.cone_dbm(ap.p0_dbm, ap.eta, ap.position, at) + own,
                   static_cast<double>(defaults), std::log10(model.distance_m(ap.position, at))});
      k_lo = std::min(k_lo, g.back().crossings);
      k_hi = std::max(k_hi, g.back().crossings);
    }
    if (k_hi > k_lo) {
      readings += g.size();
      aps.push_back(std::move(g));
    }
  }
  return aps;
}

}  // namespace

WallLossEstimate estimate_wall_loss(const ApMapper& mapper, const RssiModelOptions& model,
                                    const WallLossOptions& options) {
  WallLossEstimate out;
  if (!model.floor_plan || model.floor_plan->empty()) return out;
  const FloorPlan& plan = *model.floor_plan;

  std::vector<std::vector<Reading>> aps = readings_across_walls(mapper, model, plan, out.readings);
  out.aps = aps.size();
  if (out.readings < options.min_readings) return out;

  double slope = 0, sxx = 0, sum_we2 = 0, sum_w = 0;
  std::vector<std::vector<double>> r_tilde(aps.size()), k_tilde(aps.size());
  for (int it = 0; it < std::max(1, options.iterations); ++it) {
    double sxy = 0;
    sxx = 0;
    // Per AP, residual and crossings less their weighted fit on [1, log10 d]: what the AP's
    // own P(d0) and η explain does not count as the walls'.
    for (size_t a = 0; a < aps.size(); ++a) {
      const auto& g = aps[a];
      Eigen::Matrix2d xtx = Eigen::Matrix2d::Zero();
      Eigen::Vector2d xtr = Eigen::Vector2d::Zero(), xtk = Eigen::Vector2d::Zero();
      for (const Reading& x : g) {
        const Eigen::Vector2d row(1.0, x.log_distance);
        xtx += x.weight * row * row.transpose();
        xtr += x.weight * row * x.residual_db;
        xtk += x.weight * row * x.crossings;
      }
      const auto solver = xtx.ldlt();
      const Eigen::Vector2d br = solver.solve(xtr), bk = solver.solve(xtk);
      r_tilde[a].resize(g.size());
      k_tilde[a].resize(g.size());
      for (size_t i = 0; i < g.size(); ++i) {
        const Eigen::Vector2d row(1.0, g[i].log_distance);
        r_tilde[a][i] = g[i].residual_db - row.dot(br);
        k_tilde[a][i] = g[i].crossings - row.dot(bk);
        sxy += g[i].weight * k_tilde[a][i] * r_tilde[a][i];
        sxx += g[i].weight * k_tilde[a][i] * k_tilde[a][i];
      }
    }
    if (!(sxx > 1e-9)) return out;
    slope = sxy / sxx;
    // Each reading's residual about its AP's line; the Huber weights for the next round.
    std::vector<double> abs_e;
    for (size_t a = 0; a < aps.size(); ++a)
      for (size_t i = 0; i < aps[a].size(); ++i)
        abs_e.push_back(std::abs(r_tilde[a][i] - slope * k_tilde[a][i]));
    const double scale = std::max(1e-6, 1.4826 * upper_median(abs_e));
    size_t i = 0;
    sum_we2 = sum_w = 0;
    for (auto& g : aps)
      for (Reading& x : g) {
        const double e = abs_e[i++];
        x.weight = e <= options.huber_sigma * scale ? 1.0 : options.huber_sigma * scale / e;
        sum_we2 += x.weight * e * e;
        sum_w += x.weight;
      }
  }
  const double dof = std::max(1.0, sum_w - 2.0 * static_cast<double>(aps.size()) - 1.0);
  out.loss_db = std::clamp(-slope, 0.0, options.max_loss_db);
  out.standard_error_db = std::sqrt(sum_we2 / dof / sxx);
  out.ok = true;
  return out;
}

WallLossEstimate fit_wall_loss(ApMapper& mapper, RssiModelOptions& model,
                               const WallLossOptions& options) {
  WallLossEstimate last;
  for (int round = 0; round < options.rounds; ++round) {
    const WallLossEstimate e = estimate_wall_loss(mapper, model, options);
    if (!e.ok) return last;
    last = e;
    model.floor_plan =
        std::make_shared<const FloorPlan>(model.floor_plan->with_default_loss_db(e.loss_db));
    mapper.set_model(model);
    mapper.update(/*force=*/true);
  }
  return last;
}

}  // namespace wisp::wifi
