// codec_zstd: lossless depth and colour as predictor residuals in byte planes, then zstd.
//
// Framing (32 bytes, little-endian, then one zstd frame of the planes):
//   0 "WZSD"  4 u8 version (1)  5 u8 PixelFormat  6 u8 predictor  7 u8 reserved (0)
//   8 u32 width  12 u32 height  16 u16 invalid_value  18 u16 reserved (0)  20 f64 depth_unit_m
//   28 u32 size of the zstd frame.
// zstd checks its own input; a frame whose content size is not the image's is rejected
// before anything is decoded.
#include <zstd.h>

#include <atomic>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

#include "planes.hpp"
#include "wisp/codec.hpp"
#include "wisp/error.hpp"

namespace wisp {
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

/// zstd contexts reused across calls (their tables are costly to set up for every frame);
/// each call takes one, so the codec stays reentrant.
template <typename Ctx, Ctx* (*Create)(), size_t (*Free)(Ctx*)>
class Pool {
 public:
  ~Pool() {
    for (Ctx* c : free_) Free(c);
  }
  struct Lease {
    Pool* pool;
    Ctx* ctx;
    ~Lease() { pool->put(ctx); }
  };
  Lease take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return {this, Create()};
    Ctx* c = free_.back();
    free_.pop_back();
    return {this, c};
  }

 private:
  void put(Ctx* c) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(c);
  }
  std::mutex mutex_;
  std::vector<Ctx*> free_;
};

}  // namespace

class ZstdCodec : public Codec {
 public:
  static Schema schema() {
    Schema s;
    s.add("level", ValueType::kInt, "1", "",
          "zstd level: negative levels are faster and larger, 1 is the speed/ratio sweet spot "
          "on depth, up to 19 is smaller and much slower.")
        .range(-7, 19);
    s.add("predictor", ValueType::kEnum, "left", "",
          "Residual each sample is coded as: `left` (minus the left neighbour; a row's first "
          "sample minus the one above), `up` (minus the one above) or `none` (raw samples, still "
          "split into byte planes).")
        .one_of({"left", "up", "none"});
    s.add("invalid_value", ValueType::kInt, "0", "depth units",
          "Depth value meaning \"no depth\" (usually 0; some exports use 65535), swapped with 0 "
          "before coding and back after (bit-exact; stored in the header). Depth only.")
        .range(0, 65535);
    return s;
  }

  explicit ZstdCodec(const Config& c)
      : level_(static_cast<int>(c.get_int("level"))),
        invalid_(static_cast<uint16_t>(c.get_int("invalid_value"))) {
    const std::string p = c.get_string("predictor");
    predictor_ = p == "left" ? planes::Predictor::kLeft
                 : p == "up" ? planes::Predictor::kUp
                             : planes::Predictor::kNone;
  }

  std::string encoding() const override { return "zstd"; }

  Image encode(const Image& raw) const override {
    if (!raw.data || raw.data->size() != raw.raw_size() || raw.width <= 0 || raw.height <= 0)
      throw DataError("zstd encode: expected " + std::to_string(raw.raw_size()) +
                      " bytes of pixels for " + std::to_string(raw.width) + "x" +
                      std::to_string(raw.height) + ", found " +
                      std::to_string(raw.data ? raw.data->size() : 0));
    const size_t size = raw.raw_size();
    std::unique_ptr<uint8_t[]> split(new uint8_t[size]);
    if (raw.format == PixelFormat::kDepth16)
      planes::split_depth(reinterpret_cast<const uint16_t*>(raw.data->data()), raw.width,
                          raw.height, invalid_, predictor_, split.get());
    else
      planes::split_bytes(raw.data->data(), raw.width, raw.height, bytes_per_pixel(raw.format),
                          predictor_, split.get());
    auto bytes = std::make_shared<std::vector<uint8_t>>(kHeader + ZSTD_compressBound(size));
    size_t n;
    {
      auto lease = cctx_.take();
      n = ZSTD_compressCCtx(lease.ctx, bytes->data() + kHeader, bytes->size() - kHeader,
                            split.get(), size, level_);
    }
    if (ZSTD_isError(n))
      throw Error(std::string("zstd encode: ") + ZSTD_getErrorName(n), kExitFailure);
    bytes->resize(kHeader + n);
    uint8_t* h = bytes->data();
    std::memcpy(h, "WZSD", 4);
    h[4] = kVersion;
    h[5] = static_cast<uint8_t>(raw.format);
    h[6] = static_cast<uint8_t>(predictor_);
    h[7] = 0;
    put32(h + 8, static_cast<uint32_t>(raw.width));
    put32(h + 12, static_cast<uint32_t>(raw.height));
    const uint16_t invalid = raw.format == PixelFormat::kDepth16 ? invalid_ : 0;
    h[16] = static_cast<uint8_t>(invalid);
    h[17] = static_cast<uint8_t>(invalid >> 8);
    h[18] = h[19] = 0;
    std::memcpy(h + 20, &raw.depth_unit_m, 8);
    put32(h + 28, static_cast<uint32_t>(n));
    ++encoded_;
    Image out = raw;
    out.encoding = "zstd";
    out.data = std::move(bytes);
    return out;
  }

  Image decode(const Image& encoded) const override {
    const size_t size = encoded.data ? encoded.data->size() : 0;
    if (size < kHeader)
      fail(size, "truncated header: expected " + std::to_string(kHeader) + " bytes, found " +
                     std::to_string(size));
    const uint8_t* h = encoded.data->data();
    if (std::memcmp(h, "WZSD", 4) != 0) fail(0, "expected magic WZSD, found other bytes");
    if (h[4] != kVersion)
      fail(4, "expected version " + std::to_string(kVersion) + ", found " + std::to_string(h[4]));
    if (h[5] > static_cast<uint8_t>(PixelFormat::kDepth16))
      fail(5, "unknown pixel format " + std::to_string(h[5]));
    if (h[6] > static_cast<uint8_t>(planes::Predictor::kUp))
      fail(6, "unknown predictor " + std::to_string(h[6]));
    Image out = encoded;
    out.format = static_cast<PixelFormat>(h[5]);
    const auto predictor = static_cast<planes::Predictor>(h[6]);
    const uint32_t w = get32(h + 8), ht = get32(h + 12);
    if (w == 0 || ht == 0 || static_cast<uint64_t>(w) * ht > kMaxPixels)
      fail(8, "expected a frame of 1 to " + std::to_string(kMaxPixels) + " pixels, found " +
                  std::to_string(w) + "x" + std::to_string(ht));
    if ((encoded.width && static_cast<uint32_t>(encoded.width) != w) ||
        (encoded.height && static_cast<uint32_t>(encoded.height) != ht))
      fail(8, "header says " + std::to_string(w) + "x" + std::to_string(ht) + ", the image says " +
                  std::to_string(encoded.width) + "x" + std::to_string(encoded.height));
    out.width = static_cast<int>(w);
    out.height = static_cast<int>(ht);
    const uint16_t invalid = static_cast<uint16_t>(h[16] | h[17] << 8);
    if (out.format == PixelFormat::kDepth16) std::memcpy(&out.depth_unit_m, h + 20, 8);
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
    std::unique_ptr<uint8_t[]> split(new uint8_t[raw]);
    size_t n;
    {
      auto lease = dctx_.take();
      n = ZSTD_decompressDCtx(lease.ctx, split.get(), raw, h + kHeader, frame);
    }
    if (ZSTD_isError(n)) fail(kHeader, std::string("corrupt zstd frame (") + ZSTD_getErrorName(n) + ")");
    if (n != raw) fail(kHeader, "zstd frame decodes to " + std::to_string(n) + " bytes, expected " + std::to_string(raw));
    auto pixels = std::make_shared<std::vector<uint8_t>>(raw);
    if (out.format == PixelFormat::kDepth16)
      planes::join_depth(split.get(), out.width, out.height, invalid, predictor,
                         reinterpret_cast<uint16_t*>(pixels->data()));
    else
      planes::join_bytes(split.get(), out.width, out.height, bytes_per_pixel(out.format),
                         predictor, pixels->data());
    ++decoded_;
    out.encoding.clear();
    out.data = std::move(pixels);
    return out;
  }

  Metrics metrics() const override {
    return {{"encoded_frames", static_cast<double>(encoded_)},
            {"decoded_frames", static_cast<double>(decoded_)}};
  }

 private:
  int level_;
  uint16_t invalid_;
  planes::Predictor predictor_;
  mutable Pool<ZSTD_CCtx, ZSTD_createCCtx, ZSTD_freeCCtx> cctx_;
  mutable Pool<ZSTD_DCtx, ZSTD_createDCtx, ZSTD_freeDCtx> dctx_;
  mutable std::atomic<uint64_t> encoded_{0};
  mutable std::atomic<uint64_t> decoded_{0};
};

}  // namespace wisp

WISP_PLUGIN(wisp::ZstdCodec, wisp::PluginKind::kCodec, "codec_zstd", "1.0.0",
            "Lossless depth and colour: predictor residuals in byte planes, then zstd")
