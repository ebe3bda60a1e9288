// codec_zstd: lossless depth and colour as predictor residuals in byte planes, then zstd
// (stream format in zstd_stream.hpp).
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "codec_zstd_options.hpp"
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
  static Schema schema() { return zstd_stream::zstd_codec_schema(); }

  explicit ZstdCodec(const Config& c) : params_(zstd_stream::read_zstd_codec_options(c).params) {}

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
