#pragma once
// Where a live sample's time goes between the robot's capture and the pose the server sends
// back: plugins of one run mark the stages they see (the ROS bridge when a frame's messages
// were read off the socket, paired, released by the time ordering and handed to the run; the
// tracker how long it tracked and mapped), keyed by the sample's time, and the publisher takes
// them when it publishes the sample's pose. Process-wide because the stages happen in
// different plugins; off (every call returns at once) until a consumer enables it, so a run
// on files records nothing. Wall-clock seconds (system_clock), the clock a robot on the same
// machine stamps its frames with. A fixed ring of recent samples: nothing is allocated.
#include <array>
#include <optional>

namespace wisp::live_stages {

enum Stage : int {
  kReceived = 0,  ///< wall s: the last of the sample's messages read off the socket
  kPaired,        ///< wall s: the source had the whole sample (colour and depth paired)
  kReleased,      ///< wall s: the time ordering let it go
  kHanded,        ///< wall s: the source handed it to the run
  kTrackingMs,    ///< ms: the tracker's work on it (features, pose)
  kMappingMs,     ///< ms: mapping done in line before its pose was known (local BA)
  kKeyframe,      ///< 1 when the tracker made the frame a keyframe
  kCount
};

/// A sample's stages; 0 where a stage was not marked.
using Stamps = std::array<double, kCount>;

/// Wall-clock seconds since the epoch.
double wall_now();

void set_enabled(bool on);
bool enabled();

/// Sets `stage` of the sample at time `t` to `value`; with kReceived, the later of the marks
/// (a frame is received once its last message is). Does nothing when disabled.
void mark(double t, Stage stage, double value);

/// The stages of the sample at `t`, removed from the record; nullopt when none was marked.
std::optional<Stamps> take(double t);

}  // namespace wisp::live_stages
