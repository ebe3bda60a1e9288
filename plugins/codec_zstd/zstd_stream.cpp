// The codec_zstd stream format; see zstd_stream.hpp.
#include "zstd_stream.hpp"

#include <cstring>
#include <memory>
#include <string>

#include "wisp/error.hpp"

namespace wisp::zstd_stream {
namespace {

constexpr size_t kHeader = 32;
constexpr uint8_t kVersion = 1;
constexpr uint64_t kMaxPixels = uint64_t{1} << 26;

void put32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint32_t get32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}
[[noreturn]] void fail(size_t offset, const std::string& what) {
  throw DataError("zstd stream: " + what + " at byte offset " + std::to_string(offset));
}

/// The residual planes between the predictor and zstd, kept per thread and grown only, so a
/// frame allocates nothing (and faults no fresh pages in) once the first has been coded.
uint8_t* planes_scratch(size_t size) {
  thread_local std::vector<uint8_t> scratch;
  if (scratch.size() < size) scratch.resize(size);
  return scratch.data();
}

}  // namespace

void encode(const Image& raw, const Params& params, ZSTD_CCtx* ctx, std::vector<uint8_t>& bytes) {
  if (!raw.data || raw.data->size() != raw.raw_size() || raw.width <= 0 || raw.height <= 0)
    throw DataError("zstd encode: expected " + std::to_string(raw.raw_size()) +
                    " bytes of pixels for " + std::to_string(raw.width) + "x" +
                    std::to_string(raw.height) + ", found " +
                    std::to_string(raw.data ? raw.data->size() : 0));
  const size_t size = raw.raw_size();
  const bool depth = raw.format == PixelFormat::kDepth16;
  uint8_t* split = planes_scratch(size);
  if (depth)
    planes::split_depth(reinterpret_cast<const uint16_t*>(raw.data->data()), raw.width,
                        raw.height, params.invalid, params.predictor, split);
  else
    planes::split_bytes(raw.data->data(), raw.width, raw.height, bytes_per_pixel(raw.format),
                        params.predictor, split);
  bytes.resize(kHeader + ZSTD_compressBound(size));
  const size_t n = ZSTD_compressCCtx(ctx, bytes.data() + kHeader, bytes.size() - kHeader,
                                     split, size, params.level);
  if (ZSTD_isError(n))
    throw Error(std::string("zstd encode: ") + ZSTD_getErrorName(n), kExitFailure);
  bytes.resize(kHeader + n);
  uint8_t* h = bytes.data();
  std::memcpy(h, "WZSD", 4);
  h[4] = kVersion;
  h[5] = static_cast<uint8_t>(raw.format);
  h[6] = static_cast<uint8_t>(params.predictor);
  h[7] = 0;
  put32(h + 8, static_cast<uint32_t>(raw.width));
  put32(h + 12, static_cast<uint32_t>(raw.height));
  const uint16_t invalid = depth ? params.invalid : 0;
  h[16] = static_cast<uint8_t>(invalid);
  h[17] = static_cast<uint8_t>(invalid >> 8);
  h[18] = h[19] = 0;
  std::memcpy(h + 20, &raw.depth_unit_m, 8);
  put32(h + 28, static_cast<uint32_t>(n));
}

void decode(const uint8_t* h, size_t size, int width, int height, ZSTD_DCtx* ctx, Image& result) {
  if (size < kHeader)
    fail(size, "truncated header: expected " + std::to_string(kHeader) + " bytes, found " +
                   std::to_string(size));
  if (std::memcmp(h, "WZSD", 4) != 0) fail(0, "expected magic WZSD, found other bytes");
  if (h[4] != kVersion)
    fail(4, "expected version " + std::to_string(kVersion) + ", found " + std::to_string(h[4]));
  if (h[5] > static_cast<uint8_t>(PixelFormat::kDepth16))
    fail(5, "unknown pixel format " + std::to_string(h[5]));
  if (h[6] > static_cast<uint8_t>(planes::Predictor::kUp))
    fail(6, "unknown predictor " + std::to_string(h[6]));
  Image out;  // the header's fields; the pixels go straight into `result`
  out.format = static_cast<PixelFormat>(h[5]);
  const auto predictor = static_cast<planes::Predictor>(h[6]);
  const uint32_t w = get32(h + 8), ht = get32(h + 12);
  if (w == 0 || ht == 0 || static_cast<uint64_t>(w) * ht > kMaxPixels)
    fail(8, "expected a frame of 1 to " + std::to_string(kMaxPixels) + " pixels, found " +
                std::to_string(w) + "x" + std::to_string(ht));
  if ((width && static_cast<uint32_t>(width) != w) || (height && static_cast<uint32_t>(height) != ht))
    fail(8, "header says " + std::to_string(w) + "x" + std::to_string(ht) + ", the image says " +
                std::to_string(width) + "x" + std::to_string(height));
  out.width = static_cast<int>(w);
  out.height = static_cast<int>(ht);
  const uint16_t invalid = static_cast<uint16_t>(h[16] | h[17] << 8);
  std::memcpy(&out.depth_unit_m, h + 20, 8);
  const size_t frame = get32(h + 28);
  if (frame != size - kHeader)
    fail(28, "header announces a zstd frame of " + std::to_string(frame) + " bytes, found " +
                 std::to_string(size - kHeader));
  const size_t raw = out.raw_size();
  const unsigned long long content = ZSTD_getFrameContentSize(h + kHeader, frame);
  if (content != raw)
    fail(kHeader, "expected a zstd frame of " + std::to_string(raw) + " content bytes, found " +
                      (content == ZSTD_CONTENTSIZE_ERROR     ? std::string("no valid frame")
                       : content == ZSTD_CONTENTSIZE_UNKNOWN ? std::string("an unknown size")
                                                             : std::to_string(content)));
  uint8_t* split = planes_scratch(raw);
  const size_t n = ZSTD_decompressDCtx(ctx, split, raw, h + kHeader, frame);
  if (ZSTD_isError(n))
    fail(kHeader, std::string("corrupt zstd frame (") + ZSTD_getErrorName(n) + ")");
  if (n != raw)
    fail(kHeader, "zstd frame decodes to " + std::to_string(n) + " bytes, expected " +
                      std::to_string(raw));
  std::vector<uint8_t>& pixels = reusable_bytes(result, raw);
  if (out.format == PixelFormat::kDepth16)
    planes::join_depth(split, out.width, out.height, invalid, predictor,
                       reinterpret_cast<uint16_t*>(pixels.data()));
  else
    planes::join_bytes(split, out.width, out.height, bytes_per_pixel(out.format), predictor,
                       pixels.data());
  result.width = out.width;
  result.height = out.height;
  result.format = out.format;
  result.depth_unit_m = out.depth_unit_m;
  result.encoding.clear();
}

}  // namespace wisp::zstd_stream
