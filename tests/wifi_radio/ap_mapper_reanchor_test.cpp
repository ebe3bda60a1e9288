// Readings tied to their poses' times follow a pose source that revises its past: a stretch
// first placed metres off (as an estimator does before a loop closure) maps its AP off by as
// much, and once the poses are revised the re-anchored map finds the AP where it is.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ap_mapper.hpp"

namespace wisp::wifi {
namespace {

const Eigen::Vector2d kAp(6.0, 4.0);
const Eigen::Vector2d kFirstGuessOff(4.0, -3.0);  // where the first estimate of the walk was

// The walk's true pose at time t: 10 m along y = 0, then 10 m up x = 10, at 0.5 m/s.
Eigen::Vector2d truth_at(double t) {
  return t <= 20 ? Eigen::Vector2d(0.5 * t, 0.0) : Eigen::Vector2d(10.0, 0.5 * (t - 20));
}

// One AP heard along the walk, P(d0) -40 dBm, η 2, 2 dB of seeded noise, mapped at the
// first (offset) estimate of each pose.
ApMapper walk(bool with_times) {
  ApMapperOptions o;
  o.model.sigma_db = 2.0;
  ApMapper mapper(o);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 2.0);
  for (double t = 0; t <= 40; t += 1.0) {
    const Eigen::Vector2d at = truth_at(t);
    const double rssi = -40.0 - 20.0 * std::log10(o.model.distance_m(kAp, at)) + noise(rng);
    if (with_times) mapper.add_at(t, "ap", at + kFirstGuessOff, rssi);
    else mapper.add("ap", at + kFirstGuessOff, rssi);
  }
  mapper.update(/*force=*/true);
  return mapper;
}

TEST(ApMapperReanchor, AStretchTheEstimatorCorrectsLeavesNoErrorInTheMap) {
  ApMapper mapper = walk(true);
  ASSERT_EQ(mapper.aps().count("ap"), 1u);
  const double before = (mapper.aps().at("ap").position - kAp).norm();
  EXPECT_GT(before, 3.0);  // the map carries the stretch's 5 m error
  const size_t moved = mapper.reanchor([](double t) { return std::optional(truth_at(t)); });
  EXPECT_EQ(moved, 41u);
  mapper.update(/*force=*/true);
  const double after = (mapper.aps().at("ap").position - kAp).norm();
  std::cout << "AP error before " << before << " m, after re-anchoring " << after << " m\n";
  EXPECT_LT(after, 1.0);
  // The same poses again: nothing moves, nothing is solved.
  EXPECT_EQ(mapper.reanchor([](double t) { return std::optional(truth_at(t)); }), 0u);
  EXPECT_EQ(mapper.update(/*force=*/true), 0u);
}

TEST(ApMapperReanchor, ReadingsWithoutATimeStayWhereTheyWereMapped) {
  ApMapper mapper = walk(false);
  const Eigen::Vector2d before = mapper.aps().at("ap").position;
  EXPECT_EQ(mapper.reanchor([](double t) { return std::optional(truth_at(t)); }), 0u);
  mapper.update(/*force=*/true);
  EXPECT_EQ(mapper.aps().at("ap").position, before);
}

}  // namespace
}  // namespace wisp::wifi
