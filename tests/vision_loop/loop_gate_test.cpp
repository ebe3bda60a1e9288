// vision_orb's loop gate (plugins/vision_orb/loop_gate.*): a loop the detector verified is
// refused when the WiFi fixes or the scans at its two keyframes say the places differ.
#include <gtest/gtest.h>

#include "loop_gate.hpp"
#include "wifi_scan_support.hpp"

namespace wisp::vision {
namespace {

using test::scan;

LoopGateOptions fixes_only() {
  LoopGateOptions o;
  o.fingerprints = false;
  return o;
}

TEST(LoopGate, AcceptsALoopWhoseFixesAgreeWithItsMotionAndRefusesOneBeyondTheChi2Gate) {
  LoopGate gate(fixes_only());
  const Eigen::Matrix2d one_m2 = Eigen::Matrix2d::Identity();  // σ 1 m per fix
  gate.add_fix(10, {0, 0}, one_m2);
  gate.add_fix(50, {3, 0}, one_m2);
  gate.add_fix(90, {6, 0}, one_m2);
  const Eigen::Matrix2d none = Eigen::Matrix2d::Zero();
  // Fixes 3 m apart, the loop says 3 m: no disagreement.
  EXPECT_TRUE(gate.check(10, 50, {3, 0}, none).accepted());
  // The loop says they are one place: d = 3 m, S = 2 m², d² = 4.5 < 9.21.
  EXPECT_TRUE(gate.check(10, 50, {0, 0}, none).accepted());
  // 6 m apart: d² = 36 / 2 = 18 > 9.21.
  EXPECT_EQ(gate.check(10, 90, {0, 0}, none).kind, LoopVerdict::Kind::kRejectedWifi);
  // The loop's own uncertainty widens the gate: S = 2 + 2 = 4 m², d² = 9 < 9.21.
  EXPECT_TRUE(gate.check(10, 90, {0, 0}, 2 * Eigen::Matrix2d::Identity()).accepted());
  Metrics m;
  gate.put_metrics(m);
  EXPECT_EQ(m.at("loop.rejected_wifi"), 1);
  EXPECT_EQ(m.at("loop.unchecked_no_wifi"), 0);
  EXPECT_EQ(m.count("loop.rejected_fingerprint"), 0u);
}

TEST(LoopGate, AKeyframeWithNoFixWithinMaxDtIsCountedUncheckedNotRefused) {
  LoopGateOptions o = fixes_only();
  o.max_dt_s = 1.5;
  LoopGate gate(o);
  gate.add_fix(10, {0, 0}, Eigen::Matrix2d::Identity());
  gate.add_fix(50, {100, 0}, Eigen::Matrix2d::Identity());
  // 48 s has its fix 2 s away: beyond max_dt, so the 100 m disagreement is never seen.
  EXPECT_TRUE(gate.check(10, 48, {0, 0}, Eigen::Matrix2d::Zero()).accepted());
  EXPECT_EQ(gate.check(10, 49, {0, 0}, Eigen::Matrix2d::Zero()).kind,
            LoopVerdict::Kind::kRejectedWifi);
  Metrics m;
  gate.put_metrics(m);
  EXPECT_EQ(m.at("loop.unchecked_no_wifi"), 1);
  EXPECT_EQ(m.at("loop.rejected_wifi"), 1);
}

TEST(LoopGate, RefusesKeyframesWhoseScansDifferBeyondTheFingerprintGateAndReportsTheDistance) {
  LoopGateOptions o;
  o.wifi_gate = false;
  o.fingerprints = true;
  o.fingerprint_max_db = 20;
  LoopGate gate(o);
  gate.add_scan(10, scan({{"a", -50}, {"b", -60}}));
  gate.add_scan(50, scan({{"a", -52}, {"b", -61}}));
  gate.add_scan(90, scan({{"c", -50}, {"d", -55}}));
  const LoopVerdict same = gate.check(10, 50, {0, 0}, Eigen::Matrix2d::Zero());
  EXPECT_TRUE(same.accepted());
  ASSERT_TRUE(same.fingerprint_db);
  EXPECT_NEAR(*same.fingerprint_db, std::sqrt((4.0 + 1) / 2), 1e-12);
  const LoopVerdict other = gate.check(10, 90, {0, 0}, Eigen::Matrix2d::Zero());
  EXPECT_EQ(other.kind, LoopVerdict::Kind::kRejectedFingerprint);
  ASSERT_TRUE(other.fingerprint_db);
  EXPECT_GT(*other.fingerprint_db, 20);
  // A keyframe with no scan near it: no distance, not refused.
  const LoopVerdict unheard = gate.check(10, 200, {0, 0}, Eigen::Matrix2d::Zero());
  EXPECT_TRUE(unheard.accepted());
  EXPECT_FALSE(unheard.fingerprint_db);
  Metrics m;
  gate.put_metrics(m);
  EXPECT_EQ(m.at("loop.rejected_fingerprint"), 1);
}

}  // namespace
}  // namespace wisp::vision
