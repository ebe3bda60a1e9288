// The record of a live sample's stages (wisp/live_stages.hpp): nothing while disabled, each
// stage kept per sample time, the later receipt of a frame's two messages, taken once.
#include "wisp/live_stages.hpp"

#include <gtest/gtest.h>

namespace wisp {
namespace {

struct Enabled {
  Enabled() { live_stages::set_enabled(true); }
  ~Enabled() { live_stages::set_enabled(false); }
};

TEST(LiveStages, DisabledRecordsNothing) {
  live_stages::set_enabled(false);
  live_stages::mark(10.0, live_stages::kPaired, 5.0);
  Enabled on;
  EXPECT_FALSE(live_stages::take(10.0));
}

TEST(LiveStages, KeepsEachSamplesStagesTakenOnceAndTheLaterReceipt) {
  Enabled on;
  live_stages::mark(1.5, live_stages::kReceived, 100.2);
  live_stages::mark(1.5, live_stages::kReceived, 100.1);  // the colour came first
  live_stages::mark(1.5, live_stages::kTrackingMs, 12.5);
  live_stages::mark(2.5, live_stages::kHanded, 200.0);
  const auto a = live_stages::take(1.5);
  ASSERT_TRUE(a);
  EXPECT_EQ((*a)[live_stages::kReceived], 100.2);
  EXPECT_EQ((*a)[live_stages::kTrackingMs], 12.5);
  EXPECT_EQ((*a)[live_stages::kHanded], 0);  // not marked: the other sample's
  EXPECT_FALSE(live_stages::take(1.5));
  const auto b = live_stages::take(2.5);
  ASSERT_TRUE(b);
  EXPECT_EQ((*b)[live_stages::kHanded], 200.0);
}

TEST(LiveStages, AFullRingReusesTheOldestSlot) {
  Enabled on;
  for (int i = 0; i < 1000; ++i) live_stages::mark(i, live_stages::kPaired, i + 0.5);
  EXPECT_FALSE(live_stages::take(0));  // long overwritten
  const auto newest = live_stages::take(999);
  ASSERT_TRUE(newest);
  EXPECT_EQ((*newest)[live_stages::kPaired], 999.5);
}

}  // namespace
}  // namespace wisp
