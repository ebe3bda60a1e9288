// vision_orb's WiFi fingerprint distance (plugins/vision_orb/wifi_fingerprint.*), which gates
// loop closures on what the radio heard at the two keyframes.
#include <gtest/gtest.h>

#include <cmath>

#include "wifi_fingerprint.hpp"
#include "wifi_scan_support.hpp"

namespace wisp::vision {
namespace {

using test::scan;

TEST(WifiFingerprint, SamePlaceIsCloseOtherPlaceIsFar) {
  const Fingerprint here = fingerprint_of(scan({{"a", -50}, {"b", -60}, {"c", -70}}));
  const Fingerprint again = fingerprint_of(scan({{"a", -53}, {"b", -58}, {"c", -71}}));
  const Fingerprint there = fingerprint_of(scan({{"c", -52}, {"d", -55}, {"e", -65}}));
  EXPECT_NEAR(fingerprint_distance_db(here, again, 10, -95), std::sqrt((9 + 4 + 1) / 3.0), 1e-12);
  // Union {a, b, c, d, e}: a and b unheard there, d and e unheard here (floor -95).
  const double far = std::sqrt((45.0 * 45 + 35 * 35 + 18 * 18 + 40 * 40 + 30 * 30) / 5);
  EXPECT_NEAR(fingerprint_distance_db(here, there, 10, -95), far, 1e-12);
  EXPECT_DOUBLE_EQ(fingerprint_distance_db(here, here, 10, -95), 0);
}

TEST(WifiFingerprint, OnlyTheStrongestApsCountAndEmptyScansGiveNoDistance) {
  // top_k 1: only a (strongest of both); the weak disagreement on c does not count.
  const Fingerprint x = fingerprint_of(scan({{"a", -40}, {"c", -90}}));
  const Fingerprint y = fingerprint_of(scan({{"a", -42}, {"c", -60}}));
  EXPECT_DOUBLE_EQ(fingerprint_distance_db(x, y, 1, -95), 2);
  EXPECT_LT(fingerprint_distance_db(x, Fingerprint{}, 10, -95), 0);
  // An AP listed twice in a scan (two radios) keeps its stronger reading.
  EXPECT_DOUBLE_EQ(fingerprint_of(scan({{"a", -70}, {"a", -65}})).at("a"), -65);
}

}  // namespace
}  // namespace wisp::vision
