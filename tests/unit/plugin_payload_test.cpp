// A sample type core does not know: a PluginPayload is read back only under the name it was
// made with, shares one immutable value between its copies, and leaves the built-in payloads'
// indices (which StreamInfo stores) where they were.
#include <gtest/gtest.h>

#include "wisp/sample.hpp"

namespace wisp {
namespace {

struct Barometer {
  double pressure_pa = 0;
};

TEST(PluginPayload, IsReadBackOnlyUnderItsOwnName) {
  Sample s{1.0, "baro", make_plugin_payload("test.barometer", Barometer{101325.0})};
  const Barometer* b = plugin_payload<Barometer>(s, "test.barometer");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->pressure_pa, 101325.0);
  EXPECT_EQ(plugin_payload<Barometer>(s, "test.thermometer"), nullptr);
  // A copy of the sample (one per sensor) shares the value instead of copying it.
  const Sample copy = s;
  EXPECT_EQ(plugin_payload<Barometer>(copy, "test.barometer"), b);
  // A built-in payload is not a plugin's.
  const Sample wifi{1.0, "wifi", WifiScan{}};
  EXPECT_EQ(plugin_payload<Barometer>(wifi, "test.barometer"), nullptr);
  const Sample empty{1.0, "baro", PluginPayload{"test.barometer", nullptr}};
  EXPECT_EQ(plugin_payload<Barometer>(empty, "test.barometer"), nullptr);
}

TEST(PluginPayload, ComesAfterTheBuiltInPayloadsSoTheirIndicesStay) {
  EXPECT_EQ(payload_index_of<OdometrySample>(), 0u);
  EXPECT_EQ(payload_index_of<ImuSample>(), 5u);
  EXPECT_EQ(payload_index_of<PluginPayload>(), 6u);
  EXPECT_EQ(std::variant_size_v<SamplePayload>, 7u);
}

}  // namespace
}  // namespace wisp
