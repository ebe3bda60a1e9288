// `wisp codec`: see codec_command.hpp.
#include "codec_command.hpp"
#include "outputs/json_text.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>

#include "loader.hpp"
#include "wisp/codec.hpp"
#include "wisp/config.hpp"
#include "wisp/error.hpp"
#include "wisp/limits.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

const char* const kUsage =
    "usage: wisp codec encode --codec NAME [--set k=v]... [--width W --height H --format "
    "depth16|gray8|rgb8|bgr8 --depth-unit M] IN OUT\n"
    "       wisp codec decode --codec NAME [--set k=v]... IN OUT\n"
    "       wisp codec bench DIR [--json] [--codec NAME[:k=v,...]]... [--frames N] "
    "[--this-allocator]\n"
    "       (all take --plugin-path DIR)";

[[noreturn]] void usage(const std::string& what) {
  throw ConfigError(what + "\n" + kUsage);
}

struct Options {
  std::vector<std::string> positional;
  std::vector<std::string> codecs;  // --codec, as written
  std::vector<std::string> sets;
  std::vector<std::string> plugin_paths;
  int width = 0, height = 0;
  std::string format;
  double depth_unit_m = 0.001;
  bool json = false;
  bool this_allocator_only = false;  // bench: no child run with the other malloc setting
  size_t frames = 0;  // 0: all
};

int to_int(const std::string& flag, const std::string& v) {
  try {
    size_t used = 0;
    const int n = std::stoi(v, &used);
    if (used == v.size() && n > 0) return n;
  } catch (const std::exception&) {
  }
  usage(flag + ": expected a positive integer, found '" + v + "'");
}

Options parse(const std::vector<std::string>& args) {
  Options o;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) usage(a + ": expected a value");
      return args[++i];
    };
    if (a == "--codec") o.codecs.push_back(value());
    else if (a == "--set") o.sets.push_back(value());
    else if (a == "--plugin-path") o.plugin_paths.push_back(value());
    else if (a == "--width") o.width = to_int(a, value());
    else if (a == "--height") o.height = to_int(a, value());
    else if (a == "--format") o.format = value();
    else if (a == "--frames") o.frames = static_cast<size_t>(to_int(a, value()));
    else if (a == "--depth-unit") {
      const std::string v = value();
      try {
        size_t used = 0;
        o.depth_unit_m = std::stod(v, &used);
        if (used != v.size()) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        usage("--depth-unit: expected metres per unit, found '" + v + "'");
      }
      // NaN, inf and 0 would turn every depth into NaN, inf or 0 without a word.
      if (!std::isfinite(o.depth_unit_m) || o.depth_unit_m <= 0)
        usage("--depth-unit: expected a finite number of metres per unit above 0, found '" + v +
              "'");
    } else if (a == "--json") o.json = true;
    else if (a == "--this-allocator") o.this_allocator_only = true;
    else if (a.size() > 2 && a.compare(0, 2, "--") == 0) usage("unknown option '" + a + "'");
    else o.positional.push_back(a);
  }
  return o;
}

/// A codec made from "rvl", "codec_zstd:level=3,predictor=up" or "jpeg" plus --set overrides.
class CodecMaker {
 public:
  explicit CodecMaker(const std::vector<std::string>& paths) : loader_(paths) {}

  PluginHandle<Codec> make(const std::string& spec, const std::vector<std::string>& sets = {}) {
    std::string name = spec.substr(0, spec.find(':'));
    ConfigNode node;
    node.kind = ConfigNode::Kind::kMap;
    if (name == "jpeg") {
      name = "png";
      apply_override(node, "format=jpeg");
    }
    if (name.compare(0, 6, "codec_") != 0) name = "codec_" + name;
    if (spec.find(':') != std::string::npos) {
      std::string rest = spec.substr(spec.find(':') + 1);
      for (size_t start = 0; start <= rest.size();) {
        const size_t comma = std::min(rest.find(',', start), rest.size());
        if (comma > start) apply_override(node, rest.substr(start, comma - start));
        start = comma + 1;
      }
    }
    for (const auto& s : sets) apply_override(node, s);
    const FoundPlugin& found = loader_.find(name, PluginKind::kCodec);
    found.descriptor->schema().validate(node, "--codec " + spec);
    auto root = std::make_shared<ConfigNode>(node);
    return loader_.create<Codec>(found, Config(root, root.get(), "--codec " + spec, 1));
  }

 private:
  PluginLoader loader_;
};

std::shared_ptr<std::vector<uint8_t>> read_bytes(const std::string& path) {
  std::string text;
  const std::string problem = read_input_file(path, &text, kMaxImageFileBytes);
  if (problem.rfind("cannot open", 0) == 0)
    throw DataError("cannot read '" + path + "': no such file or not readable");
  if (!problem.empty()) throw DataError("'" + path + "': " + problem);
  return std::make_shared<std::vector<uint8_t>>(text.begin(), text.end());
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw Error("cannot write '" + path + "'", kExitFailure);
}

bool is_png(const std::string& path) {
  return path.size() > 4 && path.substr(path.size() - 4) == ".png";
}

PixelFormat format_of(const std::string& name) {
  if (name == "depth16") return PixelFormat::kDepth16;
  if (name == "gray8") return PixelFormat::kGray8;
  if (name == "rgb8") return PixelFormat::kRgb8;
  if (name == "bgr8") return PixelFormat::kBgr8;
  usage("--format: expected depth16, gray8, rgb8 or bgr8, found '" + name + "'");
}

/// `codec` decoding the bytes of `path`: a codec names the byte offset but cannot know the file.
Image decode_file(const Codec& codec, const Image& encoded, const std::string& path) {
  try {
    return codec.decode(encoded);
  } catch (const DataError& e) {
    throw DataError("'" + path + "': " + e.what());
  }
}

/// Raw pixels from a PNG file (through codec_png) or a raw buffer described by the options.
Image read_raw(CodecMaker& maker, const std::string& path, const Options& o) {
  Image img;
  if (!is_png(path) && (!o.width || !o.height || o.format.empty()))
    usage("a raw input needs --width, --height and --format (or give a .png file)");
  img.data = read_bytes(path);
  img.depth_unit_m = o.depth_unit_m;
  if (is_png(path)) {
    img.encoding = "png";
    img.format = PixelFormat::kDepth16;  // a hint only: the file says what it holds
    Image raw = decode_file(*maker.make("png"), img, path);
    raw.depth_unit_m = o.depth_unit_m;
    return raw;
  }
  img.width = o.width;
  img.height = o.height;
  img.format = format_of(o.format);
  if (img.data->size() != img.raw_size())
    throw DataError("'" + path + "': expected " + std::to_string(img.raw_size()) +
                    " bytes for " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                    " " + o.format + ", file ends at byte offset " +
                    std::to_string(img.data->size()));
  return img;
}

int encode_or_decode(CodecMaker& maker, const Options& o, bool encode, std::ostream& out) {
  if (o.positional.size() != 2) usage("expected IN and OUT");
  if (o.codecs.size() != 1) usage("expected one --codec");
  auto codec = maker.make(o.codecs[0], o.sets);
  const std::string& in = o.positional[0];
  const std::string& dst = o.positional[1];
  if (encode) {
    const Image raw = read_raw(maker, in, o);
    const Image enc = codec->encode(raw);
    write_bytes(dst, *enc.data);
    out << in << ": " << raw.width << "x" << raw.height << ", " << raw.raw_size() << " -> "
        << enc.data->size() << " bytes (ratio "
        << static_cast<double>(raw.raw_size()) / enc.data->size() << ") as " << enc.encoding
        << " -> " << dst << "\n";
    return kExitOk;
  }
  Image enc;
  enc.encoding = codec->encoding();
  enc.data = read_bytes(in);
  enc.depth_unit_m = o.depth_unit_m;
  const Image raw = decode_file(*codec, enc, in);
  if (is_png(dst))
    write_bytes(dst, *maker.make("png")->encode(raw).data);
  else
    write_bytes(dst, *raw.data);
  out << in << ": " << raw.width << "x" << raw.height << " decoded -> " << dst << "\n";
  return kExitOk;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The glibc settings under which freed memory is kept rather than returned to the kernel, so
// that a fresh buffer a frame costs no page faults; the bench compares against them.
const char* const kKeepMemoryEnv =
    "MALLOC_MMAP_THRESHOLD_=1000000000 MALLOC_TRIM_THRESHOLD_=1000000000";

std::string allocator_label() {
  return std::getenv("MALLOC_MMAP_THRESHOLD_") || std::getenv("MALLOC_TRIM_THRESHOLD_")
             ? "glibc keeps"
             : "default";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// One codec over the frames, either through encode()/decode() (a new buffer each call) or
/// through encode_into()/decode_into() with one encoded and one decoded image kept across
/// frames (what a live link does).
nlohmann::json bench_one(const Codec& codec, const std::string& spec,
                         const std::vector<Image>& frames, bool reuse) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> enc_ms, dec_ms;
  double raw_bytes = 0, enc_bytes = 0;
  bool exact = true;
  Image enc_kept, dec_kept;
  for (const Image& raw : frames) {
    const Image* enc = &enc_kept;
    const Image* dec = &dec_kept;
    Image enc_new, dec_new;
    const auto t0 = Clock::now();
    if (reuse)
      codec.encode_image_into(raw, enc_kept);
    else
      enc = &(enc_new = codec.encode(raw));
    const auto t1 = Clock::now();
    if (reuse)
      codec.decode_into(enc_kept, dec_kept);
    else
      dec = &(dec_new = codec.decode(*enc));
    const auto t2 = Clock::now();
    enc_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    dec_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    raw_bytes += raw.raw_size();
    enc_bytes += enc->data->size();
    exact = exact && *dec->data == *raw.data && dec->width == raw.width &&
            dec->height == raw.height && dec->format == raw.format;
  }
  const double frame_mb = raw_bytes / frames.size() / 1e6;
  return {{"codec", spec},
          {"buffers", reuse ? "reused" : "new"},
          {"allocator", allocator_label()},
          {"frames", frames.size()},
          {"ratio", raw_bytes / enc_bytes},
          {"encode_ms", median(enc_ms)},
          {"decode_ms", median(dec_ms)},
          {"encode_mb_s", frame_mb / (median(enc_ms) / 1e3)},
          {"decode_mb_s", frame_mb / (median(dec_ms) / 1e3)},
          {"bit_exact", exact}};
}

/// The same bench in a child `wisp` run with kKeepMemoryEnv; empty when it cannot be run.
nlohmann::json bench_keeping_memory(const Options& o, const std::string& self, std::string* why) {
  std::string cmd = std::string(kKeepMemoryEnv) + " " + shell_quote(self) + " codec bench " +
                    shell_quote(o.positional[0]) + " --json --this-allocator";
  for (const auto& c : o.codecs) cmd += " --codec " + shell_quote(c);
  for (const auto& p : o.plugin_paths) cmd += " --plugin-path " + shell_quote(p);
  if (o.frames) cmd += " --frames " + std::to_string(o.frames);
  cmd += " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) {
    *why = "cannot start " + self;
    return {};
  }
  std::string text;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) text.append(buf, n);
  const int status = ::pclose(pipe);
  if (status != 0) {
    *why = "the child run failed: " + text;
    return {};
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const std::exception&) {
    *why = "the child run printed no JSON: " + text;
    return {};
  }
}

int bench(CodecMaker& maker, const Options& o, const std::string& self, std::ostream& out) {
  if (o.positional.size() != 1) usage("expected DIR, a folder of depth PNGs");
  const std::string dir = o.positional[0];
  if (!fs::is_directory(dir)) throw DataError("'" + dir + "': not a folder");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (is_png(e.path().string())) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (o.frames && files.size() > o.frames) files.resize(o.frames);
  std::vector<Image> frames;
  for (const auto& f : files) {
    Image raw = read_raw(maker, f, o);
    if (raw.format != PixelFormat::kDepth16) continue;  // colour PNGs in the same folder
    frames.push_back(std::move(raw));
  }
  if (frames.empty()) throw DataError("'" + dir + "': no 16-bit depth PNG files");
  const std::vector<std::string> specs =
      o.codecs.empty() ? std::vector<std::string>{"rvl", "zstd", "png:level=1"} : o.codecs;
  nlohmann::json results = nlohmann::json::array();
  for (const auto& spec : specs) {
    auto codec = maker.make(spec);
    results.push_back(bench_one(*codec, spec, frames, false));
    results.push_back(bench_one(*codec, spec, frames, true));
  }
  // The other allocator setting, measured by a child process in the same run.
  std::string why = "run through the wisp program to measure it";
  nlohmann::json kept;
  if (!o.this_allocator_only && !self.empty() && allocator_label() == "default")
    kept = bench_keeping_memory(o, self, &why);
  if (kept.is_array())
    for (auto& r : kept) results.push_back(r);
  if (o.json) {
    out << json_text(results) << "\n";
    return kExitOk;
  }
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %-7s %-12s %6s %9s %9s %9s %9s  %s\n", "codec",
                "buffers", "malloc", "ratio", "enc ms", "dec ms", "enc MB/s", "dec MB/s",
                "bit-exact");
  out << line;
  auto find = [&](const std::string& spec, const std::string& buffers,
                  const std::string& alloc) -> const nlohmann::json* {
    for (const auto& r : results)
      if (r["codec"] == spec && r["buffers"] == buffers && r["allocator"] == alloc) return &r;
    return nullptr;
  };
  for (const auto& spec : specs)
    for (const char* alloc : {"default", "glibc keeps"})
      for (const char* buffers : {"new", "reused"}) {
        const nlohmann::json* r = find(spec, buffers, alloc);
        if (!r) continue;
        std::snprintf(line, sizeof line, "%-22s %-7s %-12s %6.2f %9.3f %9.3f %9.0f %9.0f  %s\n",
                      spec.c_str(), buffers, alloc, (*r)["ratio"].get<double>(),
                      (*r)["encode_ms"].get<double>(), (*r)["decode_ms"].get<double>(),
                      (*r)["encode_mb_s"].get<double>(), (*r)["decode_mb_s"].get<double>(),
                      (*r)["bit_exact"].get<bool>() ? "yes" : "NO");
        out << line;
      }
  out << frames.size() << " frames from " << dir << " (medians per frame); malloc \"glibc keeps\": "
      << kKeepMemoryEnv << (kept.is_array() ? "" : " (not measured: " + why + ")") << "\n";
  // The figure that matters for a live link: reused buffers with the default allocator,
  // against fresh buffers when glibc keeps freed memory (no page faults either way).
  for (const auto& spec : specs) {
    const nlohmann::json* live = find(spec, "reused", "default");
    const nlohmann::json* ideal = find(spec, "new", "glibc keeps");
    if (!live || !ideal) continue;
    std::snprintf(line, sizeof line,
                  "%s reused/default vs new/glibc keeps: encode %.2fx, decode %.2fx\n",
                  spec.c_str(),
                  (*live)["encode_mb_s"].get<double>() / (*ideal)["encode_mb_s"].get<double>(),
                  (*live)["decode_mb_s"].get<double>() / (*ideal)["decode_mb_s"].get<double>());
    out << line;
  }
  if (frames.size() < 400)
    out << "note: " << frames.size()
        << " frames; on fewer than ~400 the cost of fresh buffers may not show (malloc's "
           "threshold adapts)\n";
  return kExitOk;
}

}  // namespace

int codec_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                  const std::string& self) {
  for (const auto& a : args)
    if (a == "-h" || a == "--help") {
      out << kUsage
          << "\n\n"
             "Encodes or decodes one image with a codec plugin, or measures every codec (ratio,\n"
             "encode and decode speed, bit-exactness) on a folder of 16-bit depth PNGs: with\n"
             "new buffers each frame (encode/decode) and with buffers reused across frames\n"
             "(encode_into/decode_into), under the default malloc and, in a child run, with\n"
             "glibc keeping freed memory (MALLOC_MMAP_THRESHOLD_ and MALLOC_TRIM_THRESHOLD_\n"
             "1e9), all in one table.\n"
             "\n"
             "  --codec NAME      the codec plugin (rvl, png, zstd, ...); bench: repeatable,\n"
             "                    NAME:k=v,... sets its keys (default: every codec found)\n"
             "  --set k=v         encode/decode: one key of the codec (repeatable)\n"
             "  --width W, --height H, --format F, --depth-unit M\n"
             "                    encode of a raw file: its size, pixel format and metres per\n"
             "                    depth unit (default 0.001)\n"
             "  --frames N        bench: the first N frames only\n"
             "  --json            bench: a JSON array instead of the table\n"
             "  --this-allocator  bench: only this process's malloc setting (no child run)\n"
             "  --plugin-path DIR look for codec plugins in DIR first (repeatable)\n"
             "  -h, --help        this text\n";
      return kExitOk;
    }
  try {
    if (args.empty()) usage("expected encode, decode or bench");
    const Options o = parse(args);
    if (args[0] != "encode" && args[0] != "decode" && args[0] != "bench")
      usage("unknown subcommand '" + args[0] + "'");
    // The loader outlives the handler below: an exception a plugin threw has its code in the
    // plugin's library, which must still be mapped when we read what() from it.
    CodecMaker maker(o.plugin_paths);
    try {
      if (args[0] == "bench") return bench(maker, o, self, out);
      return encode_or_decode(maker, o, args[0] == "encode", out);
    } catch (const Error& e) {
      err << "wisp codec: " << e.what() << "\n";
      return e.exit_code();
    }
  } catch (const Error& e) {
    err << "wisp codec: " << e.what() << "\n";
    return e.exit_code();
  }
}

}  // namespace wisp
