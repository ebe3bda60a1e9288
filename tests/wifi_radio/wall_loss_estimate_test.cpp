// The wall loss estimated from mapping readings made here through a known multi-wall model:
// the loss is recovered from a map first fitted with a wrong one, and with no wall of the
// plan's default between AP and readings there is nothing to estimate.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "ap_mapper.hpp"
#include "wall_loss_estimate.hpp"

namespace wisp::wifi {
namespace {

constexpr double kTrueLossDb = 4.0;

// Four partitions across a 26 m x 16 m floor, at x = 5, 10, 15, 20.
std::vector<WallSegment> partitions(double loss_db) {
  std::vector<WallSegment> w;
  for (double x : {5.0, 10.0, 15.0, 20.0}) w.push_back({{x, -8.5}, {x, 8.5}, loss_db});
  return w;
}

// Three APs heard on a lattice through the partitions, P(d0) -40 dBm, η 2, 2 dB of seeded
// noise; mapped with walls that lose `assumed_db` each.
ApMapper survey(const std::vector<WallSegment>& truth, double assumed_db, unsigned seed,
                RssiModelOptions* model) {
  const FloorPlan true_plan(truth, kTrueLossDb);
  model->min_distance_m = 1.0;
  model->sigma_db = 2.0;
  model->floor_plan = std::make_shared<const FloorPlan>(truth, assumed_db);
  ApMapperOptions o;
  o.model = *model;
  ApMapper mapper(o);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 2.0);
  const std::vector<Eigen::Vector2d> aps = {{2.5, 3}, {12.5, -4}, {22.5, 5}};
  for (size_t a = 0; a < aps.size(); ++a)
    for (double x = 0.5; x < 26; x += 1.0)
      for (double y = -7.5; y <= 7.5; y += 1.5) {
        const Eigen::Vector2d at(x, y);
        const double d = std::sqrt((at - aps[a]).squaredNorm() + 1.0);
        const double rssi = -40.0 - 20.0 * std::log10(d) - true_plan.loss_db(aps[a], at) + noise(rng);
        mapper.add("ap" + std::to_string(a), at, rssi);
      }
  mapper.update(/*force=*/true);
  return mapper;
}

TEST(WallLossEstimate, RecoversTheLossOfAWallCrossingFromAMapFittedWithoutWalls) {
  RssiModelOptions model;
  ApMapper mapper = survey(partitions(-1), 0.0, 7, &model);
  const WallLossEstimate first = estimate_wall_loss(mapper, model);
  ASSERT_TRUE(first.ok);
  EXPECT_EQ(first.aps, 3u);
  const WallLossEstimate fitted = fit_wall_loss(mapper, model);
  ASSERT_TRUE(fitted.ok);
  std::cout << "first round " << first.loss_db << " dB, fitted " << fitted.loss_db << " ± "
            << fitted.standard_error_db << " dB (truth " << kTrueLossDb << ")\n";
  EXPECT_NEAR(fitted.loss_db, kTrueLossDb, 0.5);
  EXPECT_LT(fitted.standard_error_db, 0.5);
  // Re-mapping at the estimate brings it closer: the first fit had bent to the walls.
  EXPECT_LE(std::abs(fitted.loss_db - kTrueLossDb), std::abs(first.loss_db - kTrueLossDb) + 1e-9);
  // The model now carries the estimate, and the map was solved under it.
  EXPECT_DOUBLE_EQ(model.floor_plan->default_loss_db(), fitted.loss_db);
  for (const auto& [id, ap] : mapper.aps()) EXPECT_NEAR(ap.eta, 2.0, 0.3) << id;
}

TEST(WallLossEstimate, WallsThatCarryTheirOwnLossLeaveNothingToEstimate) {
  RssiModelOptions model;
  ApMapper mapper = survey(partitions(kTrueLossDb), 1.0, 7, &model);
  EXPECT_FALSE(estimate_wall_loss(mapper, model).ok);
  const auto plan = model.floor_plan;
  EXPECT_FALSE(fit_wall_loss(mapper, model).ok);
  EXPECT_EQ(model.floor_plan, plan);  // untouched
  RssiModelOptions no_plan;
  EXPECT_FALSE(estimate_wall_loss(mapper, no_plan).ok);
}

}  // namespace
}  // namespace wisp::wifi
