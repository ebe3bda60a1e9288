#include "texture.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "wisp/error.hpp"
#include "wisp/limits.hpp"

namespace wisp::sim {
namespace {

uint64_t mix(uint64_t x) {  // splitmix64 finaliser: a hash good enough for lattice noise
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Value noise on a lattice of `cells_x` cells across the texture width (so it wraps in x) and
// `cells_y` down; `wrap_y` makes it wrap in y too (floors, ceilings).
class LatticeNoise {
 public:
  LatticeNoise(uint64_t seed, int cells_x, int cells_y, bool wrap_y)
      : seed_(seed), nx_(std::max(1, cells_x)), ny_(std::max(1, cells_y)), wrap_y_(wrap_y) {}
  /// Smooth value in [0, 1) at (u, v) in [0, 1) texture coordinates.
  double at(double u, double v) const {
    const double x = u * nx_, y = v * ny_;
    const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
    const double fx = smooth(x - ix), fy = smooth(y - iy);
    const double a = lattice(ix, iy), b = lattice(ix + 1, iy);
    const double c = lattice(ix, iy + 1), d = lattice(ix + 1, iy + 1);
    return (a + (b - a) * fx) * (1 - fy) + (c + (d - c) * fx) * fy;
  }

 private:
  static double smooth(double t) { return t * t * (3 - 2 * t); }
  double lattice(int ix, int iy) const {
    ix = ((ix % nx_) + nx_) % nx_;
    if (wrap_y_) iy = ((iy % ny_) + ny_) % ny_;
    const uint64_t h = mix(seed_ ^ mix(static_cast<uint64_t>(ix) * 73856093ULL ^
                                       static_cast<uint64_t>(iy + 1000003) * 19349663ULL));
    return (h >> 11) * (1.0 / 9007199254740992.0);
  }
  uint64_t seed_;
  int nx_, ny_;
  bool wrap_y_;
};

struct Canvas {
  TextureImage& img;
  void put(int x, int y, const Eigen::Vector3d& c) {
    if (y < 0 || y >= img.height) return;
    x = ((x % img.width) + img.width) % img.width;  // wraps: patterns tile along the wall
    uint8_t* p = img.rgb.data() + (static_cast<size_t>(y) * img.width + x) * 3;
    for (int k = 0; k < 3; ++k) p[k] = static_cast<uint8_t>(std::clamp(c[k], 0.0, 255.0));
  }
  void rect(double x0, double y0, double x1, double y1, const Eigen::Vector3d& c) {
    for (int y = static_cast<int>(y0); y < static_cast<int>(y1); ++y)
      for (int x = static_cast<int>(x0); x < static_cast<int>(x1); ++x) put(x, y, c);
  }
  void disc(double cx, double cy, double r, const Eigen::Vector3d& c) {
    for (int y = static_cast<int>(cy - r); y <= static_cast<int>(cy + r); ++y)
      for (int x = static_cast<int>(cx - r); x <= static_cast<int>(cx + r); ++x)
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) put(x, y, c);
  }
  void frame(double x0, double y0, double x1, double y1, double t, const Eigen::Vector3d& c) {
    rect(x0, y0, x1, y0 + t, c);
    rect(x0, y1 - t, x1, y1, c);
    rect(x0, y0, x0 + t, y1, c);
    rect(x1 - t, y0, x1, y1, c);
  }
};

// Sharp-edged multi-scale blotches (terrazzo, camouflage): smooth noise pushed through a steep
// curve, plus fine grain. Blob junctions are the corners a feature detector finds.
void speckle(const TextureSpec& s, TextureImage& img, bool wrap_y) {
  const double width_m = img.width / img.px_per_m, height_m = img.height / img.px_per_m;
  const int cx = std::max(1, static_cast<int>(std::round(width_m / s.scale_m)));
  const int cy = std::max(1, static_cast<int>(std::round(height_m / s.scale_m)));
  const LatticeNoise coarse(s.seed, cx, cy, wrap_y), fine(s.seed + 1, 3 * cx, 3 * cy, wrap_y),
      hue(s.seed + 2, cx, cy, wrap_y), grain(s.seed + 3, 8 * cx, 8 * cy, wrap_y);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const double u = (x + 0.5) / img.width, v = (y + 0.5) / img.height;
      const double n = 0.65 * coarse.at(u, v) + 0.35 * fine.at(u, v);
      const double sharp = 1.0 / (1.0 + std::exp(-14.0 * (n - 0.5)));
      const double g = grain.at(u, v) - 0.5;
      const double level = 1.0 + s.contrast * (2.0 * sharp - 1.0 + 0.3 * g);
      const double h = (hue.at(u, v) - 0.5) * s.contrast * 0.4;
      Canvas{img}.put(x, y, {s.color[0] * level * (1 + h), s.color[1] * level,
                             s.color[2] * level * (1 - h)});
    }
  }
}

Eigen::Vector3d random_color(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(20, 240);
  return {u(rng), u(rng), u(rng)};
}

// A picture: a coloured ground with random shapes and lines of "text".
void poster(Canvas& cv, double x0, double y0, double w, double h, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0, 1);
  cv.rect(x0, y0, x0 + w, y0 + h, random_color(rng));
  const int shapes = 6 + static_cast<int>(u01(rng) * 8);
  for (int i = 0; i < shapes; ++i) {
    const double sx = x0 + u01(rng) * w, sy = y0 + u01(rng) * h;
    const double sz = (0.08 + 0.25 * u01(rng)) * std::min(w, h);
    const Eigen::Vector3d c = random_color(rng);
    if (u01(rng) < 0.5)
      cv.disc(sx, sy, sz * 0.5, c);
    else
      cv.rect(sx - sz / 2, sy - sz / 3, std::min(x0 + w, sx + sz / 2), std::min(y0 + h, sy + sz / 3), c);
  }
  const double line_h = 0.035 * h + 2;
  for (double ly = y0 + 0.7 * h; ly + line_h < y0 + h - 3; ly += 1.8 * line_h) {
    for (double lx = x0 + 0.08 * w; lx < x0 + 0.9 * w;) {
      const double word = (0.04 + 0.1 * u01(rng)) * w;
      cv.rect(lx, ly, std::min(lx + word, x0 + 0.92 * w), ly + line_h, {25, 25, 30});
      lx += word + 0.03 * w;
    }
  }
  cv.frame(x0, y0, x0 + w, y0 + h, std::max(2.0, 0.02 * w), {30, 30, 30});
}

void posters(const TextureSpec& s, TextureImage& img) {
  TextureSpec base = s;
  base.contrast = s.contrast * 0.5;
  speckle(base, img, false);
  std::mt19937_64 rng(s.seed ^ 0x5eed);
  std::uniform_real_distribution<double> u01(0, 1);
  Canvas cv{img};
  const double ppm = img.px_per_m, height_m = img.height / ppm;
  const int count = std::max(1, static_cast<int>(img.width / ppm / 1.4));
  const double spacing = static_cast<double>(img.width) / count;
  for (int k = 0; k < count; ++k) {
    const double w = (0.5 + 0.35 * u01(rng)) * ppm, h = (0.6 + 0.35 * u01(rng)) * ppm;
    const double x0 = k * spacing + (spacing - w) * u01(rng);
    const double bottom_m = 0.8 + 0.4 * u01(rng);
    poster(cv, x0, (height_m - bottom_m) * ppm - h, w, h, rng);
  }
}

void doors(const TextureSpec& s, TextureImage& img) {
  TextureSpec base = s;
  base.contrast = s.contrast * 0.3;
  speckle(base, img, false);
  std::mt19937_64 rng(s.seed ^ 0xd00);
  std::uniform_real_distribution<double> u01(0, 1);
  Canvas cv{img};
  const double ppm = img.px_per_m, height_m = img.height / ppm;
  const auto y_of = [&](double h_m) { return (height_m - h_m) * ppm; };
  const int count = std::max(1, static_cast<int>(std::round(img.width / ppm / 4.0)));
  const double spacing = static_cast<double>(img.width) / count;
  const LatticeNoise wood(s.seed + 7, 4, 60, false);
  cv.rect(0, y_of(0.1), img.width, img.height, s.color * 0.45);  // skirting board
  for (int k = 0; k < count; ++k) {
    const double x0 = k * spacing + (spacing - 1.4 * ppm) * u01(rng), w = 0.9 * ppm;
    const double top = y_of(2.05);
    const Eigen::Vector3d panel(120 + 60 * u01(rng), 80 + 30 * u01(rng), 50 + 20 * u01(rng));
    for (int y = static_cast<int>(top); y < static_cast<int>(y_of(0)); ++y)
      for (int x = static_cast<int>(x0); x < static_cast<int>(x0 + w); ++x) {
        const double g = wood.at((x - x0) / w, (y - top) / (y_of(0) - top));
        cv.put(x, y, panel * (0.8 + 0.4 * g));
      }
    cv.frame(x0 - 0.06 * ppm, top - 0.06 * ppm, x0 + w + 0.06 * ppm, y_of(0), 0.06 * ppm,
             {70, 70, 75});
    cv.rect(x0 + 0.75 * ppm, y_of(1.05), x0 + 0.85 * ppm, y_of(1.0), {200, 200, 205});
    // A room sign: white plate, dark digits.
    const double sx = x0 + w + 0.2 * ppm, sy = y_of(1.65);
    cv.rect(sx, sy, sx + 0.22 * ppm, sy + 0.14 * ppm, {235, 235, 235});
    for (int d = 0; d < 3; ++d) {
      const double dx = sx + (0.03 + 0.06 * d) * ppm;
      cv.rect(dx, sy + 0.03 * ppm, dx + 0.04 * ppm, sy + 0.11 * ppm, {20, 20, 20});
      if (u01(rng) < 0.6)
        cv.rect(dx + 0.01 * ppm, sy + 0.05 * ppm, dx + 0.04 * ppm, sy + 0.07 * ppm, {235, 235, 235});
    }
  }
}

void tiles(const TextureSpec& s, TextureImage& img) {
  const double cell = s.scale_m * img.px_per_m;
  const double grout = std::max(1.0, 0.012 * img.px_per_m);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const int ix = static_cast<int>(x / cell), iy = static_cast<int>(y / cell);
      const bool line = std::fmod(x, cell) < grout || std::fmod(y, cell) < grout;
      const double j = (mix(s.seed ^ mix(ix * 7919ULL + iy * 104729ULL)) >> 11) *
                       (1.0 / 9007199254740992.0);
      const double level = line ? 0.55 : 1.0 + s.contrast * (j - 0.5);
      Canvas{img}.put(x, y, s.color * level);
    }
  }
}

void picture(const TextureSpec& s, TextureImage& img) {
  // Bounded like every image read: imread would block on a FIFO and read a huge file whole.
  const std::string problem = input_file_problem(s.file, kMaxImageFileBytes);
  if (!problem.empty())
    throw DataError(s.file + ": " + problem + " (the image of texture '" + s.name + "')");
  cv::Mat bgr;
  try {
    bgr = cv::imread(s.file, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {  // e.g. more pixels declared than kMaxImagePixels
    throw DataError(s.file + ": unreadable image of texture '" + s.name + "' (" + e.what() +
                    "; at most " + std::to_string(kMaxImagePixels) + " pixels)");
  }
  if (bgr.empty())
    throw DataError(s.file + ": cannot read texture image of texture '" + s.name + "'");
  cv::Mat scaled, rgb;
  cv::resize(bgr, scaled, cv::Size(img.width, img.height), 0, 0, cv::INTER_AREA);
  cv::cvtColor(scaled, rgb, cv::COLOR_BGR2RGB);
  for (int y = 0; y < img.height; ++y)
    std::copy(rgb.ptr<uint8_t>(y), rgb.ptr<uint8_t>(y) + img.width * 3,
              img.rgb.begin() + static_cast<size_t>(y) * img.width * 3);
}

}  // namespace

MipChain build_mips(TextureImage base) {
  MipChain chain;
  chain.push_back(std::move(base));
  while (chain.back().width > 1 || chain.back().height > 1) {
    const TextureImage& src = chain.back();
    TextureImage dst;
    dst.width = (src.width + 1) / 2;
    dst.height = (src.height + 1) / 2;
    dst.px_per_m = src.px_per_m / 2;
    dst.rgb.resize(static_cast<size_t>(dst.width) * dst.height * 3);
    for (int y = 0; y < dst.height; ++y)
      for (int x = 0; x < dst.width; ++x)
        for (int k = 0; k < 3; ++k) {
          int sum = 0;
          for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
              const int sx = std::min(src.width - 1, 2 * x + dx);
              const int sy = std::min(src.height - 1, 2 * y + dy);
              sum += src.rgb[(static_cast<size_t>(sy) * src.width + sx) * 3 + k];
            }
          dst.rgb[(static_cast<size_t>(y) * dst.width + x) * 3 + k] = static_cast<uint8_t>((sum + 2) / 4);
        }
    chain.push_back(std::move(dst));
  }
  return chain;
}

TextureImage make_texture(const TextureSpec& spec, int width_px, int height_px,
                          double px_per_m) {
  TextureImage img;
  img.width = std::max(1, width_px);
  img.height = std::max(1, height_px);
  img.px_per_m = px_per_m;
  img.rgb.assign(static_cast<size_t>(img.width) * img.height * 3, 0);
  if (spec.kind == "plain") {
    for (size_t i = 0; i < img.rgb.size(); ++i)
      img.rgb[i] = static_cast<uint8_t>(std::clamp(spec.color[i % 3], 0.0, 255.0));
  } else if (spec.kind == "tiles") {
    tiles(spec, img);
  } else if (spec.kind == "posters") {
    posters(spec, img);
  } else if (spec.kind == "doors") {
    doors(spec, img);
  } else if (spec.kind == "image") {
    picture(spec, img);
  } else {
    speckle(spec, img, width_px == height_px);
  }
  return img;
}

}  // namespace wisp::sim
