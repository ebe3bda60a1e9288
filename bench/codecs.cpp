// Depth and colour codecs on real depth frames (7-Scenes, TUM) and simulator frames: per codec
// and level the compression ratio (median per frame), encode/decode ms per frame and MB/s of
// raw depth (thread CPU time, so other load on the machine counts less), and whether every
// frame round-tripped bit-exact; zstd and lz4 on the raw buffer as general-purpose peers
// (loaded with dlopen, skipped when absent); RVL's encode speed over PNG level 1 measured in
// this run; and the remote-SLAM bandwidth table (640x480 RGB-D at 30 fps).
//   ./build/bench/bench_codecs                      everything (a few minutes)
//   ./build/bench/bench_codecs --benchmark_filter=7scenes/rvl
#include <benchmark/benchmark.h>
#include <dlfcn.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>

#include "loader.hpp"
#include "wisp/codec.hpp"
#include "wisp/sample.hpp"
#include "wisp/source.hpp"

namespace {

namespace fs = std::filesystem;
using wisp::Image;

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

wisp::PluginLoader& loader() {
  static wisp::PluginLoader l({WISP_BUILD_PLUGIN_DIR});
  return l;
}

wisp::PluginHandle<wisp::Codec> make_codec(const std::string& plugin, const std::string& yaml) {
  const wisp::FoundPlugin& found = loader().find(plugin, wisp::PluginKind::kCodec);
  wisp::ConfigNode node = yaml.empty() ? wisp::ConfigNode{} : wisp::parse_config_string(yaml, "bench");
  if (node.is_null()) node.kind = wisp::ConfigNode::Kind::kMap;
  found.descriptor->schema().validate(node, "codecs[0]");
  auto root = std::make_shared<wisp::ConfigNode>(node);
  return loader().create<wisp::Codec>(found, wisp::Config(root, root.get(), "codecs[0]", 1));
}

Image read_file(const std::string& path, const std::string& encoding) {
  std::ifstream f(path, std::ios::binary);
  Image img;
  img.encoding = encoding;
  img.format = wisp::PixelFormat::kDepth16;
  img.data = std::make_shared<std::vector<uint8_t>>(std::istreambuf_iterator<char>(f),
                                                    std::istreambuf_iterator<char>());
  return img;
}

struct Corpus {
  std::vector<Image> depth;
  std::vector<Image> colour;
};

// --- corpora -----------------------------------------------------------------------------

Corpus load_seven_scenes() {
  Corpus c;
  const fs::path dir = fs::path(WISP_DATA_DIR) / "rgbd" / "7scenes";
  if (!fs::exists(dir)) return c;
  std::vector<std::string> depth, colour;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string p = e.path().string();
    if (p.size() > 10 && p.substr(p.size() - 10) == ".depth.png") depth.push_back(p);
    if (p.size() > 10 && p.substr(p.size() - 10) == ".color.jpg") colour.push_back(p);
  }
  std::sort(depth.begin(), depth.end());
  std::sort(colour.begin(), colour.end());
  auto png = make_codec("codec_png", "");
  auto jpeg = make_codec("codec_png", "format: jpeg");
  for (const auto& p : depth) c.depth.push_back(png->decode(read_file(p, "png")));
  for (size_t i = 0; i < colour.size(); i += 10) {
    Image enc = read_file(colour[i], "jpeg");
    enc.format = wisp::PixelFormat::kRgb8;
    c.colour.push_back(jpeg->decode(enc));
  }
  return c;
}

Corpus load_tum() {
  Corpus c;
  const fs::path dir = fs::path(WISP_DATA_DIR) / "rgbd" / "tum-frame";
  if (!fs::exists(dir / "TUM_depth.png")) return c;
  auto png = make_codec("codec_png", "");
  c.depth.push_back(png->decode(read_file((dir / "TUM_depth.png").string(), "png")));
  if (fs::exists(dir / "TUM_color.png")) {
    Image enc = read_file((dir / "TUM_color.png").string(), "png");
    enc.format = wisp::PixelFormat::kRgb8;
    c.colour.push_back(png->decode(enc));
  }
  return c;
}

Corpus load_sim() {
  Corpus c;
  try {
    const wisp::FoundPlugin& found = loader().find("sim", wisp::PluginKind::kSource);
    wisp::ConfigNode node = wisp::parse_config_string(
        "camera: {enabled: true, rate_hz: 2}\nrobot: {laps: 1, max_duration_s: 20}\n"
        "range: {enabled: false}", "bench");
    found.descriptor->schema().validate(node, "sources[0]");
    auto root = std::make_shared<wisp::ConfigNode>(node);
    auto src = loader().create<wisp::Source>(found, wisp::Config(root, root.get(), "sources[0]", 1));
    while (c.depth.size() < 30) {
      auto s = src->next();
      if (!s) break;
      if (const auto* f = std::get_if<wisp::RgbdFrame>(&s->payload)) {
        c.depth.push_back(f->depth);
        c.colour.push_back(f->color);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_codecs: no simulator frames (%s)\n", e.what());
  }
  return c;
}

const std::map<std::string, Corpus>& corpora() {
  static const std::map<std::string, Corpus> all = [] {
    std::map<std::string, Corpus> m;
    m["7scenes"] = load_seven_scenes();
    m["tum"] = load_tum();
    m["sim"] = load_sim();
    return m;
  }();
  return all;
}

// --- peers on the raw buffer (dlopen: bench links no compression library) ------------------

struct Peer {
  std::function<size_t(const uint8_t*, size_t, std::vector<uint8_t>&)> encode;
  std::function<bool(const std::vector<uint8_t>&, uint8_t*, size_t)> decode;
};

std::map<std::string, Peer> load_peers() {
  std::map<std::string, Peer> peers;
  if (void* z = dlopen("libzstd.so.1", RTLD_NOW)) {
    using Bound = size_t (*)(size_t);
    using Comp = size_t (*)(void*, size_t, const void*, size_t, int);
    using Dec = size_t (*)(void*, size_t, const void*, size_t);
    using IsErr = unsigned (*)(size_t);
    auto bound = reinterpret_cast<Bound>(dlsym(z, "ZSTD_compressBound"));
    auto comp = reinterpret_cast<Comp>(dlsym(z, "ZSTD_compress"));
    auto dec = reinterpret_cast<Dec>(dlsym(z, "ZSTD_decompress"));
    auto err = reinterpret_cast<IsErr>(dlsym(z, "ZSTD_isError"));
    if (bound && comp && dec && err)
      for (int level : {1, 3})
        peers["zstd-" + std::to_string(level) + " raw"] = {
            [=](const uint8_t* p, size_t n, std::vector<uint8_t>& out) {
              out.resize(bound(n));
              const size_t k = comp(out.data(), out.size(), p, n, level);
              out.resize(err(k) ? 0 : k);
              return out.size();
            },
            [=](const std::vector<uint8_t>& in, uint8_t* out, size_t n) {
              return dec(out, n, in.data(), in.size()) == n;
            }};
  }
  if (void* l = dlopen("liblz4.so.1", RTLD_NOW)) {
    using Bound = int (*)(int);
    using Comp = int (*)(const char*, char*, int, int);
    using Dec = int (*)(const char*, char*, int, int);
    auto bound = reinterpret_cast<Bound>(dlsym(l, "LZ4_compressBound"));
    auto comp = reinterpret_cast<Comp>(dlsym(l, "LZ4_compress_default"));
    auto dec = reinterpret_cast<Dec>(dlsym(l, "LZ4_decompress_safe"));
    if (bound && comp && dec)
      peers["lz4 raw"] = {
          [=](const uint8_t* p, size_t n, std::vector<uint8_t>& out) {
            out.resize(static_cast<size_t>(bound(static_cast<int>(n))));
            const int k = comp(reinterpret_cast<const char*>(p), reinterpret_cast<char*>(out.data()),
                               static_cast<int>(n), static_cast<int>(out.size()));
            out.resize(k > 0 ? static_cast<size_t>(k) : 0);
            return out.size();
          },
          [=](const std::vector<uint8_t>& in, uint8_t* out, size_t n) {
            return dec(reinterpret_cast<const char*>(in.data()), reinterpret_cast<char*>(out),
                       static_cast<int>(in.size()), static_cast<int>(n)) == static_cast<int>(n);
          }};
  }
  return peers;
}

// --- the measured rows ---------------------------------------------------------------------

struct Row {
  std::string corpus, codec;
  bool lossy = false;
  size_t frames = 0;
  double ratio = 0;      // median per frame
  double encode_ms = 0;  // mean per frame, thread CPU time
  double decode_ms = 0;
  double raw_bytes = 0;  // per frame
  double encoded_bytes = 0;  // median per frame
  bool exact = true;
};
std::map<std::string, Row>& rows() {
  static std::map<std::string, Row> r;
  return r;
}

/// One codec under test: encode one raw frame, decode it back into raw pixels.
/// One codec under test: raw frame -> encoded Image -> raw pixels.
struct Subject {
  std::function<Image(const Image&)> encode;
  std::function<std::shared_ptr<const std::vector<uint8_t>>(const Image&)> decode;
};

Subject plugin_subject(const std::string& plugin, const std::string& yaml) {
  auto codec = std::make_shared<wisp::PluginHandle<wisp::Codec>>(make_codec(plugin, yaml));
  return {[codec](const Image& raw) { return (*codec)->encode(raw); },
          [codec](const Image& enc) { return (*codec)->decode(enc).data; }};
}

Subject peer_subject(const Peer& p) {
  return {[p](const Image& raw) {
            auto out = std::make_shared<std::vector<uint8_t>>();
            p.encode(raw.data->data(), raw.data->size(), *out);
            Image enc = raw;
            enc.encoding = "peer";
            enc.data = out;
            return enc;
          },
          [p](const Image& enc) {
            auto out = std::make_shared<std::vector<uint8_t>>(enc.raw_size());
            if (!p.decode(*enc.data, out->data(), out->size())) out->clear();
            return std::shared_ptr<const std::vector<uint8_t>>(out);
          }};
}

/// Registers `corpus/label`: one pass for ratio and exactness, then timed encode and decode
/// passes over the frames (every `stride`-th).
void add(const std::string& corpus, const std::string& label, bool lossy, bool colour,
         size_t stride, std::function<Subject()> make) {
  const std::string key = corpus + "/" + label;
  benchmark::RegisterBenchmark(key.c_str(), [=](benchmark::State& state) {
    const Corpus& c = corpora().at(corpus);
    const std::vector<Image>& all = colour ? c.colour : c.depth;
    std::vector<const Image*> frames;
    for (size_t i = 0; i < all.size(); i += stride) frames.push_back(&all[i]);
    if (frames.empty()) {
      state.SkipWithError("no frames");
      return;
    }
    Subject s = make();
    Row row;
    row.corpus = corpus;
    row.codec = label;
    row.lossy = lossy;
    row.frames = frames.size();
    std::vector<Image> encoded;
    std::vector<double> ratios, sizes;
    for (const Image* f : frames) {
      encoded.push_back(s.encode(*f));
      const double bytes = static_cast<double>(encoded.back().data->size());
      ratios.push_back(static_cast<double>(f->data->size()) / bytes);
      sizes.push_back(bytes);
      if (!lossy) row.exact = row.exact && *s.decode(encoded.back()) == *f->data;
    }
    row.ratio = median(ratios);
    row.encoded_bytes = median(sizes);
    row.raw_bytes = static_cast<double>(frames[0]->data->size());
    double enc_s = 0, dec_s = 0;
    size_t n = 0;
    for (auto _ : state) {
      const size_t i = n++ % frames.size();
      const double t0 = cpu_seconds();
      auto e = s.encode(*frames[i]);
      const double t1 = cpu_seconds();
      auto d = s.decode(encoded[i]);
      const double t2 = cpu_seconds();
      benchmark::DoNotOptimize(e);
      benchmark::DoNotOptimize(d);
      enc_s += t1 - t0;
      dec_s += t2 - t1;
    }
    row.encode_ms = enc_s / n * 1e3;
    row.decode_ms = dec_s / n * 1e3;
    state.counters["ratio"] = row.ratio;
    state.counters["enc_ms"] = row.encode_ms;
    state.counters["dec_ms"] = row.decode_ms;
    state.counters["lossless"] = row.exact && !lossy;
    rows()[key] = row;
  })->Unit(benchmark::kMillisecond)->MinTime(0.5);
}

void register_all() {
  static std::map<std::string, Peer> peers = load_peers();
  for (const char* corpus : {"7scenes", "tum", "sim"}) {
    const bool big = std::string(corpus) == "7scenes";
    auto p = [](const std::string& plugin, const std::string& yaml) {
      return [=] { return plugin_subject(plugin, yaml); };
    };
    add(corpus, "rvl", false, false, 1, p("codec_rvl", ""));
    add(corpus, "rvl invalid=65535", false, false, 1, p("codec_rvl", "invalid_value: 65535"));
    add(corpus, "rvl ros framing", false, false, 1, p("codec_rvl", "framing: ros"));
    // The portable kernel (what a CPU without SSE4.1 runs); the default row above is `auto`.
    add(corpus, "rvl scalar", false, false, 1, p("codec_rvl", "kernel: scalar"));
    // codec_zstd's default is predictor: up, level 1.
    add(corpus, "zstd-plane -1", false, false, 1, p("codec_zstd", "level: -1"));
    add(corpus, "zstd-plane 1", false, false, 1, p("codec_zstd", "level: 1"));
    add(corpus, "zstd-plane 1 left", false, false, 1, p("codec_zstd", "level: 1\npredictor: left"));
    add(corpus, "zstd-plane 3", false, false, 1, p("codec_zstd", "level: 3"));
    add(corpus, "zstd-plane 9", false, false, big ? 10 : 1, p("codec_zstd", "level: 9"));
    add(corpus, "png 0", false, false, big ? 5 : 1, p("codec_png", "level: 0"));
    add(corpus, "png 1", false, false, 1, p("codec_png", "level: 1"));
    add(corpus, "png 1 rle", false, false, 1, p("codec_png", "level: 1\nstrategy: rle"));
    add(corpus, "png 6", false, false, big ? 10 : 1, p("codec_png", "level: 6"));
    add(corpus, "png 9", false, false, big ? 30 : 1, p("codec_png", "level: 9"));
    for (const auto& [name, peer] : peers)
      add(corpus, name, false, false, 1, [peer = peer] { return peer_subject(peer); });
    add(corpus, "jpeg 90 (colour)", true, true, 1, p("codec_png", "format: jpeg\nquality: 90"));
    add(corpus, "jpeg 75 (colour)", true, true, 1, p("codec_png", "format: jpeg\nquality: 75"));
  }
}

const Row* row(const std::string& corpus, const std::string& codec) {
  auto it = rows().find(corpus + "/" + codec);
  return it == rows().end() ? nullptr : &it->second;
}

void print_tables() {
  std::printf("\n%-8s %-18s %6s %7s %9s %9s %9s %9s %8s  %s\n", "corpus", "codec", "frames",
              "ratio", "enc ms", "dec ms", "enc MB/s", "dec MB/s", "enc fps", "lossless");
  for (const auto& [key, r] : rows())
    std::printf("%-8s %-18s %6zu %7.2f %9.3f %9.3f %9.0f %9.0f %8.1f  %s\n", r.corpus.c_str(),
                r.codec.c_str(), r.frames, r.ratio, r.encode_ms, r.decode_ms,
                r.raw_bytes / 1e3 / r.encode_ms, r.raw_bytes / 1e3 / r.decode_ms,
                1e3 / r.encode_ms, r.lossy ? "no (lossy)" : r.exact ? "yes" : "NO: MISMATCH");
  const Row* rvl = row("7scenes", "rvl");
  const Row* png1 = row("7scenes", "png 1");
  const Row* zp = row("7scenes", "zstd-plane 1");
  const Row* z1 = row("7scenes", "zstd-1 raw");
  if (rvl && png1)
    std::printf("\nRVL encode speed / PNG level 1 (7-Scenes, this run): %.1fx (bar >= 8x)\n",
                png1->encode_ms / rvl->encode_ms);
  const Row* rvl_max = row("7scenes", "rvl invalid=65535");
  const Row* rvl_scalar = row("7scenes", "rvl scalar");
  if (rvl)
    std::printf("RVL on 7-Scenes: ratio %.2f with invalid_value 0, %.2f with invalid_value 65535 "
                "(bar >= 3.5), encode %.2f GB/s (bar >= 1), decode %.2f GB/s (bar >= 1.2); %s\n",
                rvl->ratio, rvl_max ? rvl_max->ratio : 0.0, rvl->raw_bytes / 1e6 / rvl->encode_ms,
                rvl->raw_bytes / 1e6 / rvl->decode_ms,
                rvl_scalar ? ("scalar kernel: encode " +
                              std::to_string(rvl_scalar->raw_bytes / 1e6 / rvl_scalar->encode_ms)
                                  .substr(0, 4) +
                              " GB/s, decode " +
                              std::to_string(rvl_scalar->raw_bytes / 1e6 / rvl_scalar->decode_ms)
                                  .substr(0, 4) +
                              " GB/s")
                                 .c_str()
                           : "");
  if (zp)
    std::printf("codec_zstd level 1 on 7-Scenes: ratio %.2f (bar >= 7.0), encode %.2f GB/s (bar >= "
                "0.5), decode %.2f GB/s (bar >= 1)%s\n",
                zp->ratio, zp->raw_bytes / 1e6 / zp->encode_ms, zp->raw_bytes / 1e6 / zp->decode_ms,
                z1 ? (" vs zstd-1 raw: ratio " + std::to_string(z1->ratio).substr(0, 4) + ", encode " +
                      std::to_string(z1->raw_bytes / 1e6 / z1->encode_ms).substr(0, 4) + " GB/s, decode " +
                      std::to_string(z1->raw_bytes / 1e6 / z1->decode_ms).substr(0, 4) + " GB/s")
                         .c_str()
                   : "");
  // Thesis table: 640x480 RGB-D at 30 fps, median frame sizes of this run scaled to 640x480.
  const Row* jpeg = row("7scenes", "jpeg 90 (colour)");
  if (rvl && png1 && jpeg) {
    const double px = 640.0 * 480.0, fps = 30;
    auto mbit = [&](double depth_bytes, double colour_bytes) {
      return (depth_bytes + colour_bytes) * fps * 8 / 1e6;
    };
    auto depth_of = [&](const Row* r) { return r->encoded_bytes * (2 * px / r->raw_bytes); };
    const double colour = jpeg->encoded_bytes * (3 * px / jpeg->raw_bytes);
    std::printf("\nBandwidth, 640x480 RGB-D at 30 fps (7-Scenes frames; colour JPEG q90):\n");
    std::printf("  %-22s %9s %12s\n", "stream", "Mbit/s", "encode fps");
    std::printf("  %-22s %9.1f %12s\n", "raw (16-bit + RGB8)", mbit(2 * px, 3 * px), "-");
    auto line = [&](const char* name, const Row* d) {
      std::printf("  %-22s %9.1f %12.1f\n", name, mbit(depth_of(d), colour),
                  1e3 / (d->encode_ms + jpeg->encode_ms));
    };
    line("PNG-1 + JPEG", png1);
    if (const Row* png9 = row("7scenes", "png 9")) line("PNG-9 + JPEG", png9);
    line("RVL + JPEG", rvl);
    if (zp) line("zstd-plane-1 + JPEG", zp);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_tables();
  return 0;
}
