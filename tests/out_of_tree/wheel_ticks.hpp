#pragma once
// The sample two out-of-tree plugins agree on and core does not know: a differential drive's
// cumulative wheel encoder counts. wheel_ticks_source yields it, wheel_ticks_odometry turns it
// into RelativePose; the name below is their whole contract (wisp/sample.hpp, PluginPayload).
#include <cstdint>

namespace wheel_ticks {

inline constexpr const char* kPayloadType = "wheel_ticks.v1";

struct Ticks {
  int64_t left = 0, right = 0;  ///< counts since the start
};

}  // namespace wheel_ticks
