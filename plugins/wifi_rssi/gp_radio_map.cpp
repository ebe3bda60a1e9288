#include "gp_radio_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <Eigen/Cholesky>

#include "wisp/residuals/rssi.hpp"

namespace wisp::wifi {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;

struct CellKey {
  int64_t i, j;
  bool operator==(const CellKey& o) const { return i == o.i && j == o.j; }
};
struct CellHash {
  size_t operator()(const CellKey& k) const {
    return std::hash<int64_t>()(k.i * 73856093LL ^ k.j * 19349663LL);
  }
};

// Residual cells of one AP at cell size `bin_m`, in a deterministic order.
GpRadioMap::Cells bin_residuals(const std::vector<ApMapper::Reading>& readings,
                                const std::vector<double>& residuals, double bin_m) {
  struct Sum {
    double x = 0, y = 0, r = 0, n = 0;
    size_t first = 0;  ///< index of its first reading: the order cells come out in
  };
  std::unordered_map<CellKey, Sum, CellHash> sums;
  for (size_t k = 0; k < readings.size(); ++k) {
    const auto& rd = readings[k];
    const CellKey key{static_cast<int64_t>(std::floor(rd.x / bin_m)),
                      static_cast<int64_t>(std::floor(rd.y / bin_m))};
    auto [it, fresh] = sums.try_emplace(key);
    if (fresh) it->second.first = k;
    it->second.x += rd.x;
    it->second.y += rd.y;
    it->second.r += residuals[k];
    it->second.n += 1;
  }
  std::vector<const Sum*> ordered;
  ordered.reserve(sums.size());
  for (const auto& [key, s] : sums) ordered.push_back(&s);
  std::sort(ordered.begin(), ordered.end(),
            [](const Sum* a, const Sum* b) { return a->first < b->first; });
  GpRadioMap::Cells c;
  c.xy.resize(static_cast<Eigen::Index>(ordered.size()), 2);
  c.residual.resize(c.xy.rows());
  c.count.resize(c.xy.rows());
  for (Eigen::Index i = 0; i < c.xy.rows(); ++i) {
    const Sum& s = *ordered[static_cast<size_t>(i)];
    c.xy(i, 0) = s.x / s.n;
    c.xy(i, 1) = s.y / s.n;
    c.residual(i) = s.r / s.n;
    c.count(i) = s.n;
  }
  return c;
}

// K + N of one AP's cells: the kernel plus each cell's noise σ_n² / count.
Eigen::MatrixXd gram(const GpRadioMap::Cells& c, double length_m, double signal_db,
                     double noise_db) {
  const Eigen::Index n = c.xy.rows();
  Eigen::MatrixXd K(n, n);
  const double inv = -0.5 / (length_m * length_m), sf2 = signal_db * signal_db;
  for (Eigen::Index i = 0; i < n; ++i) {
    K(i, i) = sf2 + noise_db * noise_db / c.count(i);
    for (Eigen::Index j = 0; j < i; ++j)
      K(i, j) = K(j, i) = sf2 * std::exp(inv * (c.xy.row(i) - c.xy.row(j)).squaredNorm());
  }
  return K;
}

}  // namespace

double GpRadioMap::negative_log_likelihood(const std::vector<const Cells*>& aps,
                                           double length_m, double signal_db,
                                           double noise_db) {
  double total = 0;
  for (const Cells* c : aps) {
    const Eigen::LLT<Eigen::MatrixXd> llt(gram(*c, length_m, signal_db, noise_db));
    if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    const Eigen::VectorXd a = llt.matrixL().solve(c->residual);
    const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    total += 0.5 * a.squaredNorm() + 0.5 * log_det +
             0.5 * static_cast<double>(c->residual.size()) * kLog2Pi;
  }
  return total;
}

double GpRadioMap::cone_at(const ApEstimate& ap, const Eigen::Vector2d& receiver) const {
  return model_.cone_dbm(ap.p0_dbm, ap.eta, ap.position, receiver);
}

double GpRadioMap::path_loss_at(const ApEstimate& ap, const Eigen::Vector2d& receiver) const {
  return cone_at(ap, receiver) - model_.wall_loss_db(ap.position, receiver);
}

GpRadioMap::GpRadioMap(const ApMapper& mapper, const RssiModelOptions& model,
                       GpRadioMapOptions options)
    : model_(model), options_(std::move(options)) {
  for (const auto& [id, fit] : mapper.aps()) {
    ApGp& g = aps_[id];
    g.fit = fit;
    const auto& readings = mapper.readings_of(id);
    std::vector<double> residuals(readings.size());
    for (size_t k = 0; k < readings.size(); ++k)
      residuals[k] = readings[k].rssi_dbm - path_loss_at(fit, {readings[k].x, readings[k].y});
    double bin = options_.bin_m;
    g.cells = bin_residuals(readings, residuals, bin);
    while (g.cells.xy.rows() > options_.max_bins) {
      bin *= 1.5;
      g.cells = bin_residuals(readings, residuals, bin);
    }
    g.has_gp = g.cells.xy.rows() >= options_.min_cells;
    if (g.cells.xy.rows() > 0) {
      g.lo = g.cells.xy.colwise().minCoeff().transpose();
      g.hi = g.cells.xy.colwise().maxCoeff().transpose();
    } else {
      g.lo = g.hi = fit.position;
    }
  }

  // The hyperparameters: the pooled marginal likelihood of the APs with the most cells.
  std::vector<const Cells*> sample;
  for (const auto& [id, g] : aps_)
    if (g.has_gp) sample.push_back(&g.cells);
  std::stable_sort(sample.begin(), sample.end(), [](const Cells* a, const Cells* b) {
    return a->xy.rows() > b->xy.rows();
  });
  if (static_cast<int>(sample.size()) > options_.estimation_aps)
    sample.resize(static_cast<size_t>(options_.estimation_aps));
  hyper_.negative_log_likelihood = std::numeric_limits<double>::infinity();
  hyper_.aps = sample.size();
  for (const Cells* c : sample) hyper_.cells += static_cast<size_t>(c->xy.rows());
  for (double l : options_.length_m)
    for (double sf : options_.signal_sigma_db)
      for (double sn : options_.noise_sigma_db) {
        const double nll = sample.empty() ? 0.0 : negative_log_likelihood(sample, l, sf, sn);
        if (nll < hyper_.negative_log_likelihood) {
          hyper_.negative_log_likelihood = nll;
          hyper_.length_m = l;
          hyper_.signal_sigma_db = sf;
          hyper_.noise_sigma_db = sn;
        }
      }

  for (auto& [id, g] : aps_) {
    if (!g.has_gp) continue;
    const Eigen::LLT<Eigen::MatrixXd> llt(
        gram(g.cells, hyper_.length_m, hyper_.signal_sigma_db, hyper_.noise_sigma_db));
    if (llt.info() != Eigen::Success) {
      g.has_gp = false;
      continue;
    }
    const Eigen::Index n = g.cells.xy.rows();
    g.l_inv = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
    g.alpha = llt.solve(g.cells.residual);
  }
}

size_t GpRadioMap::aps_with_gp() const {
  size_t n = 0;
  for (const auto& [id, g] : aps_) n += g.has_gp ? 1 : 0;
  return n;
}

void GpRadioMap::support(const std::string& ap, double margin_m, Eigen::Vector2d* lo,
                         Eigen::Vector2d* hi) const {
  const ApGp& g = aps_.at(ap);
  *lo = g.lo.array() - margin_m;
  *hi = g.hi.array() + margin_m;
}

RssiPrediction GpRadioMap::predict(const std::string& ap, const Eigen::Vector2d& receiver) const {
  const ApGp& g = aps_.at(ap);
  RssiPrediction p{path_loss_at(g.fit, receiver), prior_variance_db2()};
  const double reach = reach_m();
  if (!g.has_gp || (receiver.array() < g.lo.array() - reach).any() ||
      (receiver.array() > g.hi.array() + reach).any())
    return p;
  Eigen::VectorXd mean, variance;
  predict(ap, Eigen::MatrixX2d(receiver.transpose()), &mean, &variance);
  return {mean(0), variance(0)};
}

double GpRadioMap::prior_variance_db2() const {
  return hyper_.signal_sigma_db * hyper_.signal_sigma_db +
         hyper_.noise_sigma_db * hyper_.noise_sigma_db;
}

void GpRadioMap::predict(const std::string& ap, const Eigen::MatrixX2d& points,
                         Eigen::VectorXd* mean, Eigen::VectorXd* variance) const {
  const ApGp& g = aps_.at(ap);
  const Eigen::Index m = points.rows();
  mean->resize(m);
  variance->setConstant(m, prior_variance_db2());
  for (Eigen::Index i = 0; i < m; ++i) (*mean)(i) = path_loss_at(g.fit, points.row(i).transpose());
  if (!g.has_gp) return;
  const double sf2 = hyper_.signal_sigma_db * hyper_.signal_sigma_db;
  const double sn2 = hyper_.noise_sigma_db * hyper_.noise_sigma_db;
  const double inv = -0.5 / (hyper_.length_m * hyper_.length_m);
  const Eigen::Index n = g.cells.xy.rows();
  Eigen::MatrixXd k(n, m);  // k(cell, point)
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      k(i, j) = sf2 * std::exp(inv * (g.cells.xy.row(i) - points.row(j)).squaredNorm());
  mean->noalias() += k.transpose() * g.alpha;
  const Eigen::MatrixXd v = g.l_inv.triangularView<Eigen::Lower>() * k;
  *variance = (sf2 - v.colwise().squaredNorm().array()).max(0.0).matrix().transpose();
  variance->array() += sn2;
}

}  // namespace wisp::wifi
