#pragma once
// The two containers an RVL stream travels in.
//
// wisp framing (32 bytes, little-endian, then the payload):
//   0 "WRVL"  4 u8 version (1)  5 u8 flags (bit 0: payload is the raw pixels, used when RVL
//   would be larger; bit 1: invalid_value was NOT swapped with 0 in this frame, because the
//   frame holds more zeros than invalid_value pixels)  6 u16 invalid_value  8 u32 width
//   12 u32 height  16 f64 depth_unit_m  24 u32 payload size  28 u32 CRC-32 (zlib) of the payload.
//   A stream written before bit 1 existed has it clear, so it still decodes with the swap.
// ROS framing (sensor_msgs/CompressedImage data of compressed_depth_image_transport with
// format "16UC1; compressedDepth rvl", 20 bytes, then the RVL stream):
//   0 i32 format (0 = INV_DEPTH)  4 f32 depthParam[2] (unused for 16-bit)  12 u32 cols
//   16 u32 rows.
// Both parsers check every field against the bytes present and throw DataError naming the
// byte offset; they never read past `size`.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace wisp::rvl {

inline constexpr char kRosFormat[] = "16UC1; compressedDepth rvl";
inline constexpr size_t kWispHeaderSize = 32;
inline constexpr size_t kRosHeaderSize = 20;
inline constexpr uint8_t kWispVersion = 1;
/// Largest frame a header may announce (pixels), so a corrupt header cannot demand gigabytes.
inline constexpr uint64_t kMaxPixels = uint64_t{1} << 26;

struct Header {
  bool ros = false;        ///< ROS framing (no invalid mapping, no CRC, no depth unit)
  bool stored = false;     ///< wisp: payload holds raw little-endian pixels
  bool swap_skipped = false;  ///< wisp: flag bit 1, `invalid` was not swapped with 0
  uint16_t invalid = 0;
  uint32_t width = 0;
  uint32_t height = 0;
  double depth_unit_m = 0.001;
  size_t payload_offset = 0;
  size_t payload_size = 0;

  /// The value the payload has swapped with 0 (0: none).
  uint16_t swap() const { return ros || swap_skipped ? 0 : invalid; }
};

/// Writes a wisp header for `payload` (already appended after kWispHeaderSize bytes of `out`).
void finish_wisp(std::vector<uint8_t>& out, const Header& h);
/// Writes the 20-byte ROS header at the start of `out` (which has room for it).
void finish_ros(std::vector<uint8_t>& out, uint32_t width, uint32_t height);

/// Parses either framing: "WRVL" at the start means wisp, anything else ROS. Checks the CRC of
/// a wisp payload.
Header parse(const uint8_t* data, size_t size);

}  // namespace wisp::rvl
