// ros_bridge's release order with fake streams (message time is the clock): samples leave in
// time order, at once when every input flows, after at most the deadline when one is silent,
// and a sample older than one already released is refused (late).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "../../plugins/ros_bridge/release_order.hpp"

namespace wisp::ros1 {
namespace {

struct Message {
  size_t input;
  double t;
};

struct Outcome {
  std::vector<double> released;  // in release order
  std::vector<double> lag;       // newest heard - stamp, when released
  size_t late = 0;
};

/// Feeds `arrivals` in order, releasing after each as the bridge does; the rest at the end.
Outcome play(const std::vector<Message>& arrivals, size_t inputs, double deadline,
             const std::vector<bool>& active = {}, const std::vector<bool>& paces = {}) {
  ReleaseOrder order(inputs, deadline);
  for (size_t i = 0; i < active.size(); ++i) order.active(i, active[i]);
  for (size_t i = 0; i < paces.size(); ++i) order.paces(i, paces[i]);
  HeldSamples<double> held;
  Outcome o;
  auto out = [&](double t, double) {
    o.released.push_back(t);
    o.lag.push_back(order.newest() - t);
  };
  for (const Message& m : arrivals) {
    order.heard(m.input, m.t);
    if (!held.hold(m.t, m.t)) ++o.late;
    held.release(order.watermark(), out);
  }
  held.release_all([&](double t, double) { o.released.push_back(t); });
  return o;
}

void sort_by_stamp(std::vector<Message>& m) {
  std::stable_sort(m.begin(), m.end(),
                   [](const Message& a, const Message& b) { return a.t < b.t; });
}

/// `n` messages of each input at its rate, arriving in stamp order (ties: input order).
std::vector<Message> streams(const std::vector<double>& rates_hz, double seconds) {
  std::vector<Message> m;
  for (size_t i = 0; i < rates_hz.size(); ++i)
    for (double t = 0; t < seconds; t += 1.0 / rates_hz[i]) m.push_back({i, t});
  sort_by_stamp(m);
  return m;
}

double max_of(const std::vector<double>& v) {
  return v.empty() ? 0 : *std::max_element(v.begin(), v.end());
}

TEST(ReleaseOrder, EveryInputFlowingReleasesAtOnceInTimeOrder) {
  // Colour and a pose stream at the same stamps, as `wisp stream` sends them.
  const auto arrivals = streams({30, 30}, 10);
  const Outcome o = play(arrivals, 2, 0.5);
  ASSERT_EQ(o.released.size(), arrivals.size());
  EXPECT_TRUE(std::is_sorted(o.released.begin(), o.released.end()));
  EXPECT_EQ(o.late, 0u);
  // Each pair of samples leaves as soon as its second input has delivered: no wait at all
  // (the fixed hold made each wait reorder_s, 0.5 s), and none is left for the end.
  EXPECT_EQ(max_of(o.lag), 0.0);
  EXPECT_EQ(o.lag.size(), arrivals.size());
}

TEST(ReleaseOrder, AFasterInputWaitsOnlyForTheSlowerOnesNextMessage) {
  const auto arrivals = streams({30, 100}, 10);  // colour 30 Hz, poses 100 Hz
  const Outcome o = play(arrivals, 2, 0.5);
  EXPECT_TRUE(std::is_sorted(o.released.begin(), o.released.end()));
  EXPECT_EQ(o.late, 0u);
  EXPECT_LE(max_of(o.lag), 1.0 / 30 + 1e-9);
}

TEST(ReleaseOrder, ASilentInputCostsAtMostTheDeadline) {
  // A WiFi input with a publisher that never sends: everything waits the deadline, no more.
  const auto flowing = streams({30, 30}, 10);
  const Outcome silent = play(flowing, 3, 0.25);
  EXPECT_TRUE(std::is_sorted(silent.released.begin(), silent.released.end()));
  EXPECT_EQ(silent.released.size(), flowing.size());
  EXPECT_LE(max_of(silent.lag), 0.25 + 1.0 / 30 + 1e-9);
  EXPECT_GE(max_of(silent.lag), 0.25 - 1e-9);
  // With no publisher on it, the input is not waited for at all.
  const Outcome none = play(flowing, 3, 0.25, {true, true, false});
  EXPECT_EQ(max_of(none.lag), 0.0);
  // A slow input (a scan every 2 s) holds the others up to the deadline, never 2 s.
  auto slow = flowing;
  for (double t = 0; t < 10; t += 2) slow.push_back({2, t});
  sort_by_stamp(slow);
  const Outcome s = play(slow, 3, 0.25);
  EXPECT_TRUE(std::is_sorted(s.released.begin(), s.released.end()));
  EXPECT_EQ(s.late, 0u);
  EXPECT_LE(max_of(s.lag), 0.25 + 1.0 / 30 + 1e-9);
}

TEST(ReleaseOrder, TopicsArrivingInterleavedWithJitterStayInTimeOrder) {
  // Each topic in order, but the topics shifted against each other by up to 80 ms.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> delay(0, 0.08);
  std::vector<std::pair<double, Message>> timed;
  for (const Message& m : streams({30, 50, 1}, 20))
    timed.push_back({m.t + (m.input == 1 ? delay(rng) : 0), m});
  // Per topic in order: a topic's delay only shifts it, it never reorders its own messages.
  double last = -1;
  for (auto& [arrive, m] : timed)
    if (m.input == 1) arrive = last = std::max(last, arrive);
  std::stable_sort(timed.begin(), timed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Message> arrivals;
  for (const auto& [arrive, m] : timed) arrivals.push_back(m);
  const Outcome o = play(arrivals, 3, 2.0);
  EXPECT_TRUE(std::is_sorted(o.released.begin(), o.released.end()));
  EXPECT_EQ(o.late, 0u);
  EXPECT_EQ(o.released.size(), arrivals.size());
}

TEST(ReleaseOrder, AScanStampedFarAheadDoesNotLetFramesOvertakeEachOther) {
  // Colour at 15 Hz arriving 20 ms after the poses (25 Hz) of the same time; one WiFi scan
  // early in the run stamped 1000 s ahead, from an input that does not pace the deadline.
  std::vector<std::pair<double, Message>> timed;
  for (const Message& m : streams({15, 25}, 10))
    timed.push_back({m.t + (m.input == 0 ? 0.02 : 0), m});
  timed.push_back({1.0, {2, 1000.0}});
  std::stable_sort(timed.begin(), timed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Message> arrivals;
  for (const auto& [arrive, m] : timed) arrivals.push_back(m);
  const Outcome o = play(arrivals, 3, 0.5, {}, {true, true, false});
  EXPECT_EQ(o.late, 0u);
  EXPECT_TRUE(std::is_sorted(o.released.begin(), o.released.end()));
  EXPECT_EQ(o.released.size(), arrivals.size());
  EXPECT_EQ(o.released.back(), 1000.0);  // the scan waits for the others, to the end
  // Had the scan paced the deadline, the poses would have gone at once and colour come late.
  EXPECT_GT(play(arrivals, 3, 0.5).late, 0u);
}

TEST(ReleaseOrder, AColourImageWaitingForItsDepthHoldsLaterSamples) {
  ReleaseOrder order(2, 0.5);
  HeldSamples<int> held;
  std::vector<double> out;
  auto take = [&](double t, int) { out.push_back(t); };
  order.heard(0, 1.0);           // colour at 1.0 arrives, its depth not yet
  order.waiting(0, 1.0);
  order.heard(1, 1.0);
  held.hold(1.0, 1);             // the pose at 1.0
  order.heard(0, 1.1);
  order.heard(1, 1.1);
  held.hold(1.1, 2);
  held.release(order.watermark(), take);
  EXPECT_EQ(out, (std::vector<double>{1.0}));  // not 1.1: the frame at 1.0 may still come
  order.waiting(0, std::nullopt);                // paired: the frame at 1.0 is a sample now
  EXPECT_TRUE(held.hold(1.0, 3));
  held.release(order.watermark(), take);
  EXPECT_EQ(out, (std::vector<double>{1.0, 1.0, 1.1}));
  EXPECT_FALSE(held.hold(1.05, 4));  // older than one released: late
}

}  // namespace
}  // namespace wisp::ros1
