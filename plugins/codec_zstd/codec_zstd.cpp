// codec_zstd: lossless depth and colour as predictor residuals in byte planes, then zstd
// (stream format in zstd_stream.hpp).
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "wisp/codec.hpp"
#include "wisp/error.hpp"
#include "zstd_stream.hpp"

namespace wisp {
namespace {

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
    s.add("predictor", ValueType::kEnum, "up", "",
          "Residual each sample is coded as: `up` (minus the one above; decodes fastest, the "
          "undo is one vector add a row), `left` (minus the left neighbour, a row's first "
          "sample minus the one above; ~2% smaller on depth, slower to decode) or `none` (raw "
          "samples, still split into byte planes).")
        .one_of({"left", "up", "none"});
    s.add("invalid_value", ValueType::kInt, "0", "depth units",
          "Depth value meaning \"no depth\" (usually 0; some exports use 65535), swapped with 0 "
          "before coding and back after (bit-exact; stored in the header). Depth only.")
        .range(0, 65535);
    return s;
  }

  explicit ZstdCodec(const Config& c) {
    params_.level = static_cast<int>(c.get_int("level"));
    params_.invalid = static_cast<uint16_t>(c.get_int("invalid_value"));
    const std::string p = c.get_string("predictor");
    params_.predictor = p == "left" ? planes::Predictor::kLeft
                        : p == "up" ? planes::Predictor::kUp
                                    : planes::Predictor::kNone;
  }

  std::string encoding() const override { return "zstd"; }

  void encode_into(const Image& raw, std::vector<uint8_t>& out) const override {
    {
      auto lease = cctx_.take();
      zstd_stream::encode(raw, params_, lease.ctx, out);
    }
    ++encoded_;
  }

  void decode_into(const Image& encoded, Image& out) const override {
    if (!encoded.data) throw DataError("zstd stream: empty, stream ends at byte offset 0");
    {
      auto lease = dctx_.take();
      zstd_stream::decode(encoded.data->data(), encoded.data->size(), encoded.width,
                          encoded.height, lease.ctx, out);
    }
    if (out.format != PixelFormat::kDepth16) out.depth_unit_m = encoded.depth_unit_m;
    ++decoded_;
  }

  Metrics metrics() const override {
    return {{"encoded_frames", static_cast<double>(encoded_)},
            {"decoded_frames", static_cast<double>(decoded_)}};
  }

 private:
  zstd_stream::Params params_;
  mutable Pool<ZSTD_CCtx, ZSTD_createCCtx, ZSTD_freeCCtx> cctx_;
  mutable Pool<ZSTD_DCtx, ZSTD_createDCtx, ZSTD_freeDCtx> dctx_;
  mutable std::atomic<uint64_t> encoded_{0};
  mutable std::atomic<uint64_t> decoded_{0};
};

}  // namespace wisp

WISP_PLUGIN(wisp::ZstdCodec, wisp::PluginKind::kCodec, "codec_zstd", "1.0.0",
            "Lossless depth and colour: predictor residuals in byte planes, then zstd")
