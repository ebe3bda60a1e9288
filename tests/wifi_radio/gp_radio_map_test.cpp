// The GP radio map (path-loss fit + GP over its residuals) and the grid locator, on readings
// made here from a known model: hand-computed likelihoods, recovered noise, located scans.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "ap_mapper.hpp"
#include "gp_locator.hpp"
#include "gp_radio_map.hpp"
#include "wisp/walkable_area.hpp"

namespace wisp::wifi {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;

double model_rssi(const Eigen::Vector2d& ap, const Eigen::Vector2d& at) {
  const double d = std::sqrt((at - ap).squaredNorm() + 1.0);  // min_distance 1 m
  return -40.0 - 20.0 * std::log10(d);
}

RssiModelOptions plain_model() {
  RssiModelOptions m;
  m.min_distance_m = 1.0;
  return m;
}

TEST(GpRadioMap, NegativeLogLikelihoodOfOneCellIsTheGaussianByHand) {
  GpRadioMap::Cells c;
  c.xy.resize(1, 2);
  c.xy << 0, 0;
  c.residual.resize(1);
  c.residual << 2.0;
  c.count.resize(1);
  c.count << 4;  // four readings: noise 3² / 4
  const double k = 5.0 * 5.0 + 9.0 / 4.0;
  const double expected = 0.5 * 4.0 / k + 0.5 * std::log(k) + 0.5 * kLog2Pi;
  EXPECT_NEAR(GpRadioMap::negative_log_likelihood({&c}, 8.0, 5.0, 3.0), expected, 1e-12);
}

TEST(GpRadioMap, NegativeLogLikelihoodOfTwoCellsUsesTheKernelBetweenThem) {
  GpRadioMap::Cells c;
  c.xy.resize(2, 2);
  c.xy << 0, 0, 3, 4;  // 5 m apart
  c.residual.resize(2);
  c.residual << 1.0, -2.0;
  c.count.resize(2);
  c.count << 1, 1;
  const double sf2 = 4.0, sn2 = 1.0, l = 5.0;
  const double a = sf2 + sn2, b = sf2 * std::exp(-25.0 / (2 * l * l));
  const double det = a * a - b * b;
  // rᵀ K⁻¹ r with K⁻¹ = [a -b; -b a] / det.
  const double quad = (a * 1.0 + a * 4.0 - 2 * b * (1.0 * -2.0)) / det;
  const double expected = 0.5 * quad + 0.5 * std::log(det) + kLog2Pi;
  EXPECT_NEAR(GpRadioMap::negative_log_likelihood({&c}, l, 2.0, 1.0), expected, 1e-12);
}

// One AP at (10, 5) heard along a 40 m × 20 m floor every metre, with seeded noise.
ApMapper survey(double noise_db, double bump_db, unsigned seed) {
  ApMapperOptions o;
  o.model = plain_model();
  o.min_observations = 3;
  ApMapper mapper(o);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise_db);
  const Eigen::Vector2d ap(10, 5);
  for (int x = 0; x <= 40; ++x)
    for (int y = 0; y <= 20; ++y) {
      const Eigen::Vector2d at(x, y);
      // A local bump the cone cannot explain: a doorway 3 dB louder around (30, 10).
      const double bump = bump_db * std::exp(-(at - Eigen::Vector2d(30, 10)).squaredNorm() / 18.0);
      mapper.add("ap", at, model_rssi(ap, at) + bump + n(rng));
    }
  mapper.update(true);
  return mapper;
}

TEST(GpRadioMap, MarginalLikelihoodPicksTheReadingNoiseTheSurveyWasDrawnWith) {
  const ApMapper mapper = survey(2.0, 0.0, 7);
  GpRadioMapOptions o;
  o.bin_m = 0.5;  // one reading a cell: the noise is seen reading by reading
  o.max_bins = 2000;
  o.length_m = {4};
  o.signal_sigma_db = {0.5};
  o.noise_sigma_db = {1, 2, 4, 8};
  const GpRadioMap map(mapper, plain_model(), o);
  EXPECT_EQ(map.hyperparameters().noise_sigma_db, 2.0);
  EXPECT_EQ(map.aps_with_gp(), 1u);
}

TEST(GpRadioMap, LearnsWhatThePathLossConeMissesAndFallsBackToItFarAway) {
  const ApMapper mapper = survey(0.5, 6.0, 3);
  GpRadioMapOptions o;
  o.length_m = {2, 4, 8};
  o.signal_sigma_db = {1, 3, 6};
  o.noise_sigma_db = {0.5, 1, 2};
  const GpRadioMap map(mapper, plain_model(), o);
  const ApEstimate& fit = map.fit("ap");
  const Eigen::Vector2d bump(30, 10);
  const RssiPrediction at_bump = map.predict("ap", bump);
  const double truth = model_rssi({10, 5}, bump) + 6.0;
  // The cone alone is off by most of the bump; the GP is within a decibel.
  EXPECT_GT(std::abs(map.path_loss_at(fit, bump) - truth), 3.0);
  EXPECT_NEAR(at_bump.mean_dbm, truth, 1.0);
  EXPECT_LT(at_bump.variance_db2, map.prior_variance_db2());
  // Far from every reading: the cone, with the prior variance.
  const Eigen::Vector2d far(200, 200);
  const RssiPrediction p = map.predict("ap", far);
  EXPECT_DOUBLE_EQ(p.mean_dbm, map.path_loss_at(fit, far));
  EXPECT_DOUBLE_EQ(p.variance_db2, map.prior_variance_db2());
  // The batch prediction is the pointwise one.
  Eigen::MatrixX2d pts(2, 2);
  pts << 30, 10, 12, 7;
  Eigen::VectorXd mean, var;
  map.predict("ap", pts, &mean, &var);
  EXPECT_NEAR(mean(0), at_bump.mean_dbm, 1e-9);
  EXPECT_NEAR(var(0), at_bump.variance_db2, 1e-9);
  EXPECT_NEAR(mean(1), map.predict("ap", {12, 7}).mean_dbm, 1e-9);
}

// Several APs surveyed noise-free on a grid; the scan is the model at `at`.
struct Floor {
  ApMapper mapper{[] {
    ApMapperOptions o;
    o.model = plain_model();
    return o;
  }()};
  std::vector<std::pair<std::string, Eigen::Vector2d>> aps;
  std::vector<UsableReading> scan_at(const Eigen::Vector2d& at) const {
    std::vector<UsableReading> s;
    for (const auto& [id, p] : aps) s.push_back({id, model_rssi(p, at), 0.0});
    std::sort(s.begin(), s.end(), [](const auto& a, const auto& b) { return a.rssi_dbm > b.rssi_dbm; });
    return s;
  }
};

Floor make_floor(const std::vector<Eigen::Vector2d>& positions) {
  Floor f;
  for (size_t i = 0; i < positions.size(); ++i) f.aps.emplace_back("ap" + std::to_string(i), positions[i]);
  for (int x = -30; x <= 30; x += 2)
    for (int y = -30; y <= 30; y += 2)
      for (const auto& [id, p] : f.aps) f.mapper.add(id, Eigen::Vector2d(x, y), model_rssi(p, {x, y}));
  f.mapper.update(true);
  return f;
}

GpRadioMapOptions small_gp() {
  GpRadioMapOptions o;
  o.length_m = {4};
  o.signal_sigma_db = {1};
  o.noise_sigma_db = {1};
  return o;
}

TEST(GpLocator, LocatesAScanWithinACellAndNeverOffTheMappedArea) {
  const Floor f = make_floor({{-20, -20}, {20, -20}, {20, 20}, {-20, 20}, {0, 0}});
  const GpRadioMap map(f.mapper, plain_model(), small_gp());
  GpLocatorOptions o;
  o.grid_m = 1.0;
  const GpLocator loc(map, f.mapper, o, std::nullopt);
  for (const Eigen::Vector2d at : {Eigen::Vector2d(7, -3), Eigen::Vector2d(-12, 15)}) {
    const GpFix fix = loc.locate(f.scan_at(at), 1.0);
    ASSERT_TRUE(fix.ok);
    EXPECT_LT((fix.position - at).norm(), 1.0) << at.transpose();
    EXPECT_FALSE(fix.multimodal);
  }
  // A scan from far outside the survey is placed on the mapped area's edge, not beyond it.
  const GpFix outside = loc.locate(f.scan_at({200, 0}), 1.0);
  ASSERT_TRUE(outside.ok);
  EXPECT_LE(outside.position.x(), loc.hi().x());
  EXPECT_GE(outside.position.x(), loc.lo().x());
  EXPECT_LE(loc.hi().x(), 30 + o.domain_margin_m + o.grid_m);
}

TEST(GpLocator, AScanTwoPlacesExplainIsMultiModalWithACovarianceSpanningBoth) {
  // Three APs on the line x = 0: (8, 0) and (-8, 0) fit a scan from either alike.
  const Floor f = make_floor({{0, -15}, {0, 0}, {0, 15}});
  const GpRadioMap map(f.mapper, plain_model(), small_gp());
  GpLocatorOptions o;
  o.grid_m = 1.0;
  const GpLocator loc(map, f.mapper, o, std::nullopt);
  const GpFix fix = loc.locate(f.scan_at({8, 0}), 1.0);
  ASSERT_TRUE(fix.ok);
  EXPECT_TRUE(fix.multimodal);
  EXPECT_NEAR(fix.position.x(), 0.0, 2.0);            // between the two
  EXPECT_GT(std::sqrt(fix.covariance(0, 0)), 6.0);    // and says so
  EXPECT_NEAR(std::abs(fix.best_cell.x()), 8.0, 1.5);
}

PolygonRings rectangle(double x0, double y0, double x1, double y1) {
  PolygonRings r;
  r.rings = {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
  r.lo = {x0, y0};
  r.hi = {x1, y1};
  return r;
}

TEST(GpLocator, AWalkableAreaLeavesTheModeInsideAShopOut) {
  // The two places of the scan above, (8, 0) and (-8, 0); the west one is inside a shop.
  const Floor f = make_floor({{0, -15}, {0, 0}, {0, 15}});
  const GpRadioMap map(f.mapper, plain_model(), small_gp());
  GpLocatorOptions o;
  o.grid_m = 1.0;
  o.walkable = std::make_shared<const WalkableArea>(
      std::vector<PolygonRings>{rectangle(-40, -40, 40, 40)},
      std::vector<PolygonRings>{rectangle(-40, -40, -2, 40)});
  const GpLocator loc(map, f.mapper, o, std::nullopt);
  const GpFix fix = loc.locate(f.scan_at({8, 0}), 1.0);
  ASSERT_TRUE(fix.ok);
  EXPECT_FALSE(fix.multimodal);
  EXPECT_LT((fix.position - Eigen::Vector2d(8, 0)).norm(), 1.5);
  EXPECT_LT(std::sqrt(fix.covariance(0, 0)), 3.0);
  // Every cell left in the likelihood has a walkable point (a cell of 1 m by the shop's wall
  // at x = -2 may keep its east part).
  for (const auto& c : loc.likelihood(f.scan_at({8, 0})).cells) EXPECT_GT(c.x(), -2.5);
}

TEST(GpLocator, ATemperatureWidensTheCovarianceAndKeepsThePoint) {
  const Floor f = make_floor({{-20, -20}, {20, -20}, {20, 20}, {-20, 20}});
  const GpRadioMap map(f.mapper, plain_model(), small_gp());
  const GpLocator loc(map, f.mapper, GpLocatorOptions{}, std::nullopt);
  const auto scan = f.scan_at({3, 4});
  const GpFix cold = loc.locate(scan, 1.0), warm = loc.locate(scan, 16.0);
  ASSERT_TRUE(cold.ok && warm.ok);
  EXPECT_EQ(cold.position, warm.position);
  EXPECT_GT(warm.covariance.trace(), 2.0 * cold.covariance.trace());
}

TEST(GpLocator, TooFewMappedApsGiveNoFix) {
  const Floor f = make_floor({{-20, -20}, {20, 20}});
  const GpRadioMap map(f.mapper, plain_model(), small_gp());
  const GpLocator loc(map, f.mapper, GpLocatorOptions{}, std::nullopt);
  EXPECT_FALSE(loc.locate(f.scan_at({0, 0}), 1.0).ok);
}

}  // namespace
}  // namespace wisp::wifi
