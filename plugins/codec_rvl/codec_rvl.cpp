// codec_rvl: lossless 16-bit depth with RVL, in wisp's framing or ROS compressedDepth's.
#include <atomic>
#include <cstring>
#include <memory>

#include "codec_rvl_options.hpp"
#include "framing.hpp"
#include "rvl.hpp"
#include "wisp/codec.hpp"
#include "wisp/error.hpp"

namespace wisp {

class RvlCodec : public Codec {
 public:
  static Schema schema() { return rvl::rvl_codec_schema(); }

  explicit RvlCodec(const Config& c) : RvlCodec(c, rvl::read_rvl_codec_options(c)) {}

  RvlCodec(const Config& c, const rvl::RvlCodecOptions& o)
      : ros_(o.framing == "ros"),
        invalid_(static_cast<uint16_t>(o.invalid_value)),
        kernel_(kernel_of(o.kernel)) {
    if (ros_ && invalid_ != 0)
      c.fail("invalid_value", "expected 0 with framing: ros (ROS receivers decode RVL without "
                              "the swap), found " + std::to_string(invalid_));
    if (kernel_ == rvl::Kernel::kSse41 && rvl::resolve(kernel_) != rvl::Kernel::kSse41)
      c.fail("kernel", "expected auto or scalar: this CPU lacks SSE4.1 or POPCNT, found sse4.1");
  }

  std::string encoding() const override { return "rvl"; }

  void encode_into(const Image& raw, std::vector<uint8_t>& bytes) const override {
    if (raw.format != PixelFormat::kDepth16)
      throw DataError("rvl codes 16-bit depth (kDepth16) only, found pixel format " +
                      std::to_string(static_cast<int>(raw.format)));
    if (!raw.data || raw.data->size() != raw.raw_size() || raw.width <= 0 || raw.height <= 0)
      throw DataError("rvl encode: expected " + std::to_string(raw.raw_size()) +
                      " bytes of pixels for " + std::to_string(raw.width) + "x" +
                      std::to_string(raw.height) + ", found " +
                      std::to_string(raw.data ? raw.data->size() : 0));
    const size_t count = static_cast<size_t>(raw.width) * raw.height;
    const auto* px = reinterpret_cast<const uint16_t*>(raw.data->data());
    rvl::Header h;
    h.width = static_cast<uint32_t>(raw.width);
    h.height = static_cast<uint32_t>(raw.height);
    if (ros_) {
      bytes.resize(rvl::kRosHeaderSize);
      rvl::encode(px, count, 0, bytes, kernel_);
      rvl::finish_ros(bytes, h.width, h.height);
    } else {
      bytes.resize(rvl::kWispHeaderSize);
      const uint16_t swap = rvl::choose_swap(px, count, invalid_, kernel_);
      rvl::encode(px, count, swap, bytes, kernel_);
      h.invalid = invalid_;
      h.swap_skipped = invalid_ != 0 && swap == 0;
      h.depth_unit_m = raw.depth_unit_m;
      if (bytes.size() - rvl::kWispHeaderSize > 2 * count) {  // noise: store instead
        h.stored = true;
        bytes.resize(rvl::kWispHeaderSize);
        bytes.insert(bytes.end(), raw.data->begin(), raw.data->end());
      }
      rvl::finish_wisp(bytes, h);
    }
    ++encoded_;
  }

  void decode_into(const Image& encoded, Image& out) const override {
    if (!encoded.data) throw DataError("rvl stream: empty, stream ends at byte offset 0");
    const std::vector<uint8_t>& in = *encoded.data;
    const rvl::Header h = rvl::parse(in.data(), in.size());
    if ((encoded.width && static_cast<uint32_t>(encoded.width) != h.width) ||
        (encoded.height && static_cast<uint32_t>(encoded.height) != h.height))
      throw DataError("rvl stream: header says " + std::to_string(h.width) + "x" +
                      std::to_string(h.height) + ", the image says " +
                      std::to_string(encoded.width) + "x" + std::to_string(encoded.height) +
                      " (byte offset " + std::to_string(h.ros ? 12 : 8) + ")");
    const size_t count = static_cast<size_t>(h.width) * h.height;
    const double unit = h.ros ? encoded.depth_unit_m : h.depth_unit_m;
    auto* px = reinterpret_cast<uint16_t*>(reusable_bytes(out, 2 * count).data());
    if (h.stored)
      std::memcpy(px, in.data() + h.payload_offset, 2 * count);
    else
      rvl::decode(in.data() + h.payload_offset, h.payload_size, h.payload_offset, px, count,
                  h.swap(), kernel_);
    ++decoded_;
    out.width = static_cast<int>(h.width);
    out.height = static_cast<int>(h.height);
    out.format = PixelFormat::kDepth16;
    out.depth_unit_m = unit;
    out.encoding.clear();
  }

  Metrics metrics() const override {
    return {{"encoded_frames", static_cast<double>(encoded_)},
            {"decoded_frames", static_cast<double>(decoded_)}};
  }

 private:
  static rvl::Kernel kernel_of(const std::string& name) {
    return name == "scalar" ? rvl::Kernel::kScalar
           : name == "sse4.1" ? rvl::Kernel::kSse41
                              : rvl::Kernel::kAuto;
  }

  bool ros_;
  uint16_t invalid_;
  rvl::Kernel kernel_;
  mutable std::atomic<uint64_t> encoded_{0};
  mutable std::atomic<uint64_t> decoded_{0};
};

}  // namespace wisp

WISP_PLUGIN(wisp::RvlCodec, wisp::PluginKind::kCodec, "codec_rvl", "1.0.0",
            "Lossless 16-bit depth with RVL (wisp or ROS compressedDepth framing)")
