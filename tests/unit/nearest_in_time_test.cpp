// The one nearest-in-time lookup (wisp/nearest_in_time.hpp): hand-computed answers for an
// empty sequence, times before the first and after the last sample, exact ties under each
// tie rule, equal stamps, and max_dt excluding a sample.
#include "wisp/nearest_in_time.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <utility>
#include <vector>

#include "wisp/estimate.hpp"

namespace wisp {
namespace {

const auto stamp = [](double s) { return s; };

std::optional<size_t> index_at(const std::vector<double>& stamps, double t, TimeTie tie) {
  return nearest_index_in_time(stamps, t, stamp, tie);
}

TEST(NearestInTime, EmptyHasNone) {
  const std::vector<double> none;
  for (TimeTie tie : {TimeTie::kLater, TimeTie::kEarlier, TimeTie::kFirstIndex}) {
    EXPECT_FALSE(index_at(none, 1.0, tie));
    EXPECT_EQ(nearest_in_time(none, 1.0, stamp, tie), nullptr);
    EXPECT_EQ(nearest_in_time_within(none, 1.0, 10.0, stamp, tie), nullptr);
  }
  EXPECT_EQ(nearest_in_time(Trajectory{}, 1.0), nullptr);
}

TEST(NearestInTime, BeforeFirstIsFirstAfterLastIsLast) {
  const std::vector<double> stamps{1.0, 2.0, 4.0};
  for (TimeTie tie : {TimeTie::kLater, TimeTie::kEarlier, TimeTie::kFirstIndex}) {
    EXPECT_EQ(index_at(stamps, -5.0, tie), 0u);
    EXPECT_EQ(index_at(stamps, 1.0, tie), 0u);
    EXPECT_EQ(index_at(stamps, 9.0, tie), 2u);
  }
}

TEST(NearestInTime, NearerNeighbourWins) {
  const std::vector<double> stamps{1.0, 2.0, 4.0};
  for (TimeTie tie : {TimeTie::kLater, TimeTie::kEarlier, TimeTie::kFirstIndex}) {
    EXPECT_EQ(index_at(stamps, 2.25, tie), 1u);  // 0.25 after 2, 1.75 before 4
    EXPECT_EQ(index_at(stamps, 3.5, tie), 2u);   // 1.5 after 2, 0.5 before 4
    EXPECT_EQ(index_at(stamps, 2.0, tie), 1u);   // exactly on a sample
  }
}

TEST(NearestInTime, TieBetweenTwoNeighboursFollowsTheRule) {
  const std::vector<double> stamps{1.0, 2.0, 4.0};  // 3 is 1 from both 2 and 4
  EXPECT_EQ(index_at(stamps, 3.0, TimeTie::kLater), 2u);
  EXPECT_EQ(index_at(stamps, 3.0, TimeTie::kEarlier), 1u);
  EXPECT_EQ(index_at(stamps, 3.0, TimeTie::kFirstIndex), 1u);
}

TEST(NearestInTime, EqualStampsBeforeTPickLastOrFirst) {
  const std::vector<double> stamps{1.0, 2.0, 2.0, 2.0, 5.0};
  EXPECT_EQ(index_at(stamps, 2.5, TimeTie::kLater), 3u);
  EXPECT_EQ(index_at(stamps, 2.5, TimeTie::kEarlier), 3u);
  EXPECT_EQ(index_at(stamps, 2.5, TimeTie::kFirstIndex), 1u);  // argmin(|stamps - 2.5|)
  // At or before the run, each rule takes its first element (the first stamp >= t).
  EXPECT_EQ(index_at(stamps, 1.75, TimeTie::kLater), 1u);
  EXPECT_EQ(index_at(stamps, 2.0, TimeTie::kEarlier), 1u);
  // After the last of equal stamps at the end.
  const std::vector<double> tail{1.0, 3.0, 3.0};
  EXPECT_EQ(index_at(tail, 4.0, TimeTie::kLater), 2u);
  EXPECT_EQ(index_at(tail, 4.0, TimeTie::kFirstIndex), 1u);
}

TEST(NearestInTime, MaxDtExcludesFartherSamples) {
  struct Fix {
    double t;
    int id;
  };
  const std::deque<Fix> fixes{{1.0, 10}, {2.0, 20}, {4.0, 40}};
  const auto time_of = [](const Fix& f) { return f.t; };
  const Fix* near = nearest_in_time_within(fixes, 2.3, 0.5, time_of, TimeTie::kEarlier);
  ASSERT_NE(near, nullptr);
  EXPECT_EQ(near->id, 20);
  EXPECT_EQ(nearest_in_time_within(fixes, 3.0, 0.5, time_of, TimeTie::kEarlier), nullptr);
  EXPECT_EQ(nearest_in_time_within(fixes, 9.0, 0.5, time_of, TimeTie::kLater), nullptr);
  // Exactly max_dt away is still within.
  near = nearest_in_time_within(fixes, 4.5, 0.5, time_of, TimeTie::kLater);
  ASSERT_NE(near, nullptr);
  EXPECT_EQ(near->id, 40);
}

TEST(NearestInTime, TrajectoryTakesTheLaterPoseOnATie) {
  Trajectory trajectory(3);
  trajectory[0].t = 0.0;
  trajectory[1].t = 1.0;
  trajectory[2].t = 2.0;
  EXPECT_EQ(nearest_in_time(trajectory, 0.5), &trajectory[1]);
  EXPECT_EQ(nearest_in_time(trajectory, 0.4), &trajectory[0]);
  EXPECT_EQ(nearest_in_time(trajectory, 7.0), &trajectory[2]);
}

}  // namespace
}  // namespace wisp
