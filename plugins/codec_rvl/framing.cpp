// Headers of the two RVL framings; see framing.hpp for the layouts.
#include "framing.hpp"

#include <zlib.h>

#include <cstring>
#include <string>

#include "wisp/error.hpp"

namespace wisp::rvl {
namespace {

void put32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint32_t get32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

uint32_t crc_of(const uint8_t* p, size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (n) {  // zlib takes uInt lengths
    const uInt chunk = n > (1u << 30) ? (1u << 30) : static_cast<uInt>(n);
    crc = crc32(crc, p, chunk);
    p += chunk;
    n -= chunk;
  }
  return static_cast<uint32_t>(crc);
}

[[noreturn]] void fail(size_t offset, const std::string& what) {
  throw DataError("rvl stream: " + what + " at byte offset " + std::to_string(offset));
}

void check_size(const Header& h, size_t width_at) {
  if (h.width == 0 || h.height == 0 ||
      static_cast<uint64_t>(h.width) * h.height > kMaxPixels)
    fail(width_at, "expected a frame of 1 to " + std::to_string(kMaxPixels) + " pixels, found " +
                       std::to_string(h.width) + "x" + std::to_string(h.height));
}

}  // namespace

void finish_wisp(std::vector<uint8_t>& out, const Header& h) {
  uint8_t* p = out.data();
  std::memcpy(p, "WRVL", 4);
  p[4] = kWispVersion;
  p[5] = static_cast<uint8_t>((h.stored ? 1 : 0) | (h.swap_skipped ? 2 : 0));
  p[6] = static_cast<uint8_t>(h.invalid);
  p[7] = static_cast<uint8_t>(h.invalid >> 8);
  put32(p + 8, h.width);
  put32(p + 12, h.height);
  uint64_t unit;
  std::memcpy(&unit, &h.depth_unit_m, 8);
  put32(p + 16, static_cast<uint32_t>(unit));
  put32(p + 20, static_cast<uint32_t>(unit >> 32));
  const size_t payload = out.size() - kWispHeaderSize;
  put32(p + 24, static_cast<uint32_t>(payload));
  put32(p + 28, crc_of(p + kWispHeaderSize, payload));
}

void finish_ros(std::vector<uint8_t>& out, uint32_t width, uint32_t height) {
  std::memset(out.data(), 0, 12);  // format INV_DEPTH = 0, depthParam unused for 16-bit
  put32(out.data() + 12, width);
  put32(out.data() + 16, height);
}

Header parse(const uint8_t* data, size_t size) {
  Header h;
  if (size >= 4 && std::memcmp(data, "WRVL", 4) == 0) {
    if (size < kWispHeaderSize)
      fail(size, "truncated wisp header: expected " + std::to_string(kWispHeaderSize) +
                     " bytes, found " + std::to_string(size));
    if (data[4] != kWispVersion)
      fail(4, "expected framing version " + std::to_string(kWispVersion) + ", found " +
                  std::to_string(data[4]));
    if (data[5] & ~3u) fail(5, "unknown flags " + std::to_string(data[5]));
    h.stored = data[5] & 1;
    h.swap_skipped = data[5] & 2;
    h.invalid = static_cast<uint16_t>(data[6] | data[7] << 8);
    h.width = get32(data + 8);
    h.height = get32(data + 12);
    check_size(h, 8);
    const uint64_t unit = get32(data + 16) | static_cast<uint64_t>(get32(data + 20)) << 32;
    std::memcpy(&h.depth_unit_m, &unit, 8);
    if (!(h.depth_unit_m > 0) || !(h.depth_unit_m < 1e6))
      fail(16, "expected a positive depth unit, found " + std::to_string(h.depth_unit_m));
    h.payload_offset = kWispHeaderSize;
    h.payload_size = get32(data + 24);
    if (h.payload_size != size - kWispHeaderSize)
      fail(24, "header announces a payload of " + std::to_string(h.payload_size) +
                   " bytes, found " + std::to_string(size - kWispHeaderSize));
    const uint32_t want = get32(data + 28);
    const uint32_t got = crc_of(data + kWispHeaderSize, h.payload_size);
    if (want != got)
      fail(28, "payload CRC-32 mismatch (header " + std::to_string(want) + ", payload " +
                   std::to_string(got) + ")");
    if (h.stored && h.payload_size != static_cast<uint64_t>(h.width) * h.height * 2)
      fail(kWispHeaderSize, "stored payload of " + std::to_string(h.payload_size) +
                                " bytes, expected 2 per pixel");
    return h;
  }
  h.ros = true;
  if (size < kRosHeaderSize)
    fail(size, "truncated ROS compressedDepth header: expected " +
                   std::to_string(kRosHeaderSize) + " bytes, found " + std::to_string(size));
  h.width = get32(data + 12);
  h.height = get32(data + 16);
  check_size(h, 12);
  h.payload_offset = kRosHeaderSize;
  h.payload_size = size - kRosHeaderSize;
  return h;
}

}  // namespace wisp::rvl
