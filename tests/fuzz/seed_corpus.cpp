// Writes the fuzzers' seed corpora from real frames: small crops of the 7-Scenes and TUM depth
// (and colour) frames, encoded the way each decoder expects its input.
//   fuzz_seed_corpus DATA_DIR OUT_DIR   (DATA_DIR = shared/data; writes OUT_DIR/<target>/)
#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "framing.hpp"
#include "jpeg_io.hpp"
#include "png_io.hpp"
#include "rvl.hpp"
#include "zstd_stream.hpp"

namespace fs = std::filesystem;
using wisp::Image;

namespace {

std::vector<uint8_t> read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write(const fs::path& dir, const std::string& name, const std::vector<uint8_t>& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

Image crop(const Image& img, int x0, int y0, int w, int h) {
  Image c = img;
  c.width = w;
  c.height = h;
  const int bpp = wisp::bytes_per_pixel(img.format);
  auto bytes = std::make_shared<std::vector<uint8_t>>(c.raw_size());
  for (int y = 0; y < h; ++y)
    std::copy_n(img.data->data() + (static_cast<size_t>(y0 + y) * img.width + x0) * bpp, w * bpp,
                bytes->data() + static_cast<size_t>(y) * w * bpp);
  c.data = bytes;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fuzz_seed_corpus DATA_DIR OUT_DIR\n");
    return 2;
  }
  const fs::path data = argv[1], out = argv[2];
  std::vector<fs::path> depth, colour;
  for (int i : {0, 150, 300, 450, 599}) {
    char name[64];
    std::snprintf(name, sizeof name, "frame-%06d", i);
    depth.push_back(data / "rgbd/7scenes" / (std::string(name) + ".depth.png"));
    colour.push_back(data / "rgbd/7scenes" / (std::string(name) + ".color.jpg"));
  }
  depth.push_back(data / "rgbd/tum-frame/TUM_depth.png");
  ZSTD_CCtx* zctx = ZSTD_createCCtx();
  int n = 0;
  for (const auto& p : depth) {
    if (!fs::exists(p)) continue;
    const std::vector<uint8_t> file = read(p);
    const Image full = wisp::png::decode(file.data(), file.size(), false, 0.001);
    for (int k = 0; k < 4; ++k) {
      const Image c = crop(full, 64 + 128 * k, 48 + 96 * k, 64, 48);
      const auto* px = reinterpret_cast<const uint16_t*>(c.data->data());
      const std::string name = "seed" + std::to_string(n++);
      for (uint16_t invalid : {uint16_t{0}, uint16_t{65535}}) {
        std::vector<uint8_t> s = {63, 47, static_cast<uint8_t>(invalid ? 1 : 0)};
        wisp::rvl::encode(px, 64 * 48, invalid, s);
        write(out / "fuzz_rvl_stream", name + "_" + std::to_string(invalid), s);
      }
      std::vector<uint8_t> ros(wisp::rvl::kRosHeaderSize);
      wisp::rvl::encode(px, 64 * 48, 0, ros);
      wisp::rvl::finish_ros(ros, 64, 48);
      write(out / "fuzz_rvl_framing", name + "_ros", ros);
      std::vector<uint8_t> w(wisp::rvl::kWispHeaderSize);
      wisp::rvl::encode(px, 64 * 48, 0, w);
      wisp::rvl::Header h;
      h.width = 64;
      h.height = 48;
      wisp::rvl::finish_wisp(w, h);
      write(out / "fuzz_rvl_framing", name + "_wisp", w);
      // invalid_value 65535: the frame's own choice of swap, recorded in the flags.
      std::vector<uint8_t> w2(wisp::rvl::kWispHeaderSize);
      const uint16_t swap = wisp::rvl::choose_swap(px, 64 * 48, 65535);
      wisp::rvl::encode(px, 64 * 48, swap, w2);
      h.invalid = 65535;
      h.swap_skipped = swap == 0;
      wisp::rvl::finish_wisp(w2, h);
      write(out / "fuzz_rvl_framing", name + "_wisp65535", w2);
      std::vector<uint8_t> png = {0};
      const std::vector<uint8_t> p1 = wisp::png::encode(c, {});
      png.insert(png.end(), p1.begin(), p1.end());
      write(out / "fuzz_png_decode", name, png);
      write(out / "fuzz_zstd_stream", name, wisp::zstd_stream::encode(c, {}, zctx));
    }
  }
  for (const auto& p : colour) {
    if (!fs::exists(p)) continue;
    const std::vector<uint8_t> file = read(p);
    const Image full = wisp::jpeg::decode(file.data(), file.size(), false);
    const Image c = crop(full, 100, 100, 48, 32);
    const std::string name = "seed" + std::to_string(n++);
    std::vector<uint8_t> j = {0};
    const std::vector<uint8_t> j1 = wisp::jpeg::encode(c, 80);
    j.insert(j.end(), j1.begin(), j1.end());
    write(out / "fuzz_jpeg_decode", name, j);
    std::vector<uint8_t> png = {1};
    const std::vector<uint8_t> p1 = wisp::png::encode(c, {});
    png.insert(png.end(), p1.begin(), p1.end());
    write(out / "fuzz_png_decode", name, png);
    write(out / "fuzz_zstd_stream", name, wisp::zstd_stream::encode(c, {}, zctx));
  }
  ZSTD_freeCCtx(zctx);
  std::printf("fuzz_seed_corpus: %d frames' crops written to %s\n", n, out.c_str());
  return n > 0 ? 0 : 3;
}
