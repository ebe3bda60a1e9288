#pragma once
// `wisp stream`: the robot side of remote RGB-D SLAM. Plays one source of a config (the
// simulator or a dataset reader) at its real rate, encodes colour (JPEG or PNG) and depth (RVL
// in ROS compressedDepth framing, or PNG level n) with the codec plugins, publishes them with
// the poses and WiFi scans on ROS topics, and prints frames/s, Mbit/s per stream and encode ms.
#include <iosfwd>
#include <string>
#include <vector>

namespace wisp::ros1 {

inline constexpr const char* kStreamUsageLine =
    "  stream CONFIG [--color jpeg|png|raw] [--depth rvl|png|raw] [--png-level N]\n"
    "         [--frames N] [--speed X] [--prefix /wisp] [--set key=value]...\n"
    "                         the robot side: publish a source's RGB-D (encoded), poses and\n"
    "                         WiFi on ROS topics at its real rate (see `wisp stream --help`)\n";

int stream_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace wisp::ros1
