// Heap allocations per frame on the live link's hot path, counted by a malloc hook in this
// binary only (malloc, calloc, realloc, memalign and friends forward to glibc and count;
// operator new goes through malloc): each codec's encode_into/decode_into with kept buffers,
// the runtime's decode of an RGB-D sample into its frame pools and, with the ROS bridge built,
// PairEncoder (wisp stream's encoder) and the bridge's message -> Image conversion. Each path
// is run once over all frames (buffers grow to their largest), then counted over a second
// pass; the same is printed for encode()/decode() (new buffers) as the baseline.
//
//   ./build/bench/bench_alloc_per_frame [--frames N]     (7-Scenes frames from shared/data)
#include <malloc.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "frame_pools.hpp"
#include "loader.hpp"
#include "wisp/codec.hpp"
#include "wisp/config.hpp"
#include "wisp/sample.hpp"

#ifdef WISP_BENCH_ROS
#include <sensor_msgs/CompressedImage.h>

#include <boost/make_shared.hpp>

#include "pair_encoder.hpp"
#include "ros_messages.hpp"
#endif

// ---- the counting hook: glibc's own entry points, counted while `g_counting` is set ----
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<uint64_t> g_allocs{0}, g_bytes{0};
inline void count(size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocs.fetch_add(1, std::memory_order_relaxed);
    g_bytes.fetch_add(n, std::memory_order_relaxed);
  }
}
}  // namespace

extern "C" {
void* malloc(size_t n) {
  count(n);
  return __libc_malloc(n);
}
void* calloc(size_t k, size_t n) {
  count(k * n);
  return __libc_calloc(k, n);
}
void* realloc(void* p, size_t n) {
  count(n);
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* memalign(size_t a, size_t n) {
  count(n);
  return __libc_memalign(a, n);
}
void* aligned_alloc(size_t a, size_t n) {
  count(n);
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, size_t a, size_t n) {
  count(n);
  void* p = __libc_memalign(a, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}

namespace wisp {
namespace {

namespace fs = std::filesystem;

struct Counted {
  double allocs = 0, bytes = 0;  // per frame
};

/// Runs `step(i)` for every frame once to warm up, then counts a second pass.
Counted count_pass(size_t frames, const std::function<void(size_t)>& step) {
  for (size_t i = 0; i < frames; ++i) step(i);
  g_allocs = 0;
  g_bytes = 0;
  g_counting = true;
  for (size_t i = 0; i < frames; ++i) step(i);
  g_counting = false;
  return {static_cast<double>(g_allocs) / frames, static_cast<double>(g_bytes) / frames};
}

std::vector<uint8_t> read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

Image encoded_file(const fs::path& p, const std::string& encoding, PixelFormat hint) {
  Image img;
  img.encoding = encoding;
  img.format = hint;
  img.data = std::make_shared<std::vector<uint8_t>>(read_file(p));
  return img;
}

class Codecs {
 public:
  Codecs() : loader_({WISP_BUILD_PLUGIN_DIR}) {}
  PluginHandle<Codec> make(const std::string& name, const std::string& yaml = "") {
    const FoundPlugin& found = loader_.find(name, PluginKind::kCodec);
    ConfigNode node = yaml.empty() ? ConfigNode{} : parse_config_string(yaml, "bench");
    if (node.is_null()) node.kind = ConfigNode::Kind::kMap;
    found.descriptor->schema().validate(node, "codecs[0]");
    auto root = std::make_shared<ConfigNode>(node);
    return loader_.create<Codec>(found, Config(root, root.get(), "codecs[0]", 1));
  }

 private:
  PluginLoader loader_;
};

void row(const char* path, const char* what, const Counted& c) {
  std::printf("  %-34s %-26s %10.2f %14.0f\n", path, what, c.allocs, c.bytes);
}

int run(size_t n) {
  const fs::path dir = fs::path(WISP_DATA_DIR) / "rgbd" / "7scenes";
  if (!fs::exists(dir / "frame-000000.depth.png")) {
    std::printf("bench_alloc_per_frame: no 7-Scenes frames under %s\n", dir.c_str());
    return 0;
  }
  Codecs codecs;
  auto png = codecs.make("codec_png");
  auto jpeg = codecs.make("codec_png", "format: jpeg");
  auto rvl = codecs.make("codec_rvl");
  auto rvl_ros = codecs.make("codec_rvl", "framing: ros");
  auto zstd = codecs.make("codec_zstd");
  std::vector<Image> depth, colour;
  for (size_t i = 0; i < n; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "frame-%06zu", i);
    const fs::path d = dir / (std::string(name) + ".depth.png");
    const fs::path c = dir / (std::string(name) + ".color.jpg");
    if (!fs::exists(d) || !fs::exists(c)) break;
    depth.push_back(png->decode(encoded_file(d, "png", PixelFormat::kDepth16)));
    colour.push_back(jpeg->decode(encoded_file(c, "jpeg", PixelFormat::kRgb8)));
  }
  n = depth.size();
  std::printf("heap allocations per frame, %zu 7-Scenes frames (640x480), second pass\n", n);
  std::printf("  %-34s %-26s %10s %14s\n", "path", "step", "allocs", "bytes");

  struct C {
    const char* name;
    const Codec* codec;
    const std::vector<Image>* frames;
  };
  const C cs[] = {{"rvl", rvl.get(), &depth},
                  {"rvl (ros framing)", rvl_ros.get(), &depth},
                  {"zstd", zstd.get(), &depth},
                  {"png level 1 (depth)", png.get(), &depth},
                  {"jpeg q90 (colour)", jpeg.get(), &colour}};
  double steady_total = 0;
  for (const C& c : cs) {
    std::vector<Image> encoded;
    for (const Image& raw : *c.frames) encoded.push_back(c.codec->encode(raw));
    Image enc, dec;
    const Counted e =
        count_pass(n, [&](size_t i) { c.codec->encode_image_into((*c.frames)[i], enc); });
    const Counted d = count_pass(n, [&](size_t i) { c.codec->decode_into(encoded[i], dec); });
    const Counted e0 = count_pass(n, [&](size_t i) { (void)c.codec->encode((*c.frames)[i]); });
    const Counted d0 = count_pass(n, [&](size_t i) { (void)c.codec->decode(encoded[i]); });
    const std::string name = std::string("codec ") + c.name;
    row(name.c_str(), "encode_into (kept)", e);
    row("", "decode_into (kept)", d);
    row("", "encode() (new)", e0);
    row("", "decode() (new)", d0);
    steady_total += e.allocs + d.allocs;
  }

  // The runtime's decode of a live RGB-D sample (JPEG colour, RVL depth) into its frame
  // pools; the sample dies before the next, as in Run's loop.
  std::vector<Image> enc_colour, enc_depth;
  for (size_t i = 0; i < n; ++i) {
    enc_colour.push_back(jpeg->encode(colour[i]));
    enc_depth.push_back(rvl_ros->encode(depth[i]));
  }
  FramePools pools;
  const std::string stream = "rgbd";
  const Counted runtime = count_pass(n, [&](size_t i) {
    Sample s{static_cast<double>(i) / 30, stream, RgbdFrame{enc_colour[i], enc_depth[i], {}}};
    auto& f = std::get<RgbdFrame>(s.payload);
    int which = 0;
    for (Image* image : {&f.color, &f.depth}) {
      const Codec* codec = ++which == 1 ? jpeg.get() : rvl_ros.get();
      Image& slot = pools.slot(s.stream, which);
      codec->decode_into(*image, slot);
      *image = slot;
    }
  });
  row("runtime decode (jpeg + rvl)", "sample -> frame pools", runtime);

#ifdef WISP_BENCH_ROS
  ros1::PairEncoder encoder;
  const Counted pair = count_pass(n, [&](size_t i) {
    const auto e = encoder.encode(jpeg.get(), colour[i], rvl_ros.get(), depth[i]);
    (void)e;
  });
  row("wisp stream PairEncoder", "jpeg + rvl encode", pair);
  std::vector<sensor_msgs::CompressedImagePtr> color_msgs, depth_msgs;
  for (size_t i = 0; i < n; ++i) {
    color_msgs.push_back(boost::make_shared<sensor_msgs::CompressedImage>(
        ros1::to_compressed_msg(enc_colour[i], i / 30.0, "camera")));
    depth_msgs.push_back(boost::make_shared<sensor_msgs::CompressedImage>(
        ros1::to_compressed_msg(enc_depth[i], i / 30.0, "camera")));
  }
  const Counted bridge = count_pass(n, [&](size_t i) {
    const Image c = ros1::from_compressed_msg(color_msgs[i], PixelFormat::kRgb8, 0.001, "c");
    const Image d = ros1::from_compressed_msg(depth_msgs[i], PixelFormat::kRgb8, 0.001, "d");
    (void)c;
    (void)d;
  });
  row("ros_bridge message -> Image", "colour + depth", bridge);
  steady_total += pair.allocs + bridge.allocs;
#endif
  steady_total += runtime.allocs;
  std::printf("\nkept-buffer paths in total: %.2f allocations a frame (target 0)\n", steady_total);
  return 0;
}

}  // namespace
}  // namespace wisp

int main(int argc, char** argv) {
  size_t frames = 60;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--frames") == 0) frames = std::strtoul(argv[i + 1], nullptr, 10);
  return wisp::run(frames);
}
