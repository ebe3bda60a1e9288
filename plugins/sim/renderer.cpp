#include "renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace wisp::sim {
namespace {

constexpr size_t kColorNoise = size_t{1} << 20;  // noise tables; a frame starts at a random
constexpr size_t kUnitNoise = size_t{1} << 18;   // offset, so frames do not repeat a pattern
constexpr int kFloorTexels = 1024;               // floor/ceiling textures: power of two, wraps
constexpr double kNear = 0.01;                   // plan clipping distance for projection
const float kInf = std::numeric_limits<float>::infinity();

uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

struct CamFrame {  // plan camera frame: z ahead, x to the right
  Eigen::Vector2d o, f, r;
  explicit CamFrame(const Pose2& p)
      : o(p.x, p.y), f(std::cos(p.theta), std::sin(p.theta)), r(f.y(), -f.x()) {}
  Eigen::Vector2d to_cam(const Eigen::Vector2d& w) const {  // (x, z)
    const Eigen::Vector2d d = w - o;
    return {d.dot(r), d.dot(f)};
  }
};

// Projects segment a-b (world) into the columns it covers; for each, `hit(u, t, z)` with t
// the position along the segment (0 at a, 1 at b) and z the depth along the optical axis.
template <typename Hit>
void raster_segment(const CamFrame& cam, const CameraOptions& o, const Eigen::Vector2d& a,
                    const Eigen::Vector2d& b, Hit&& hit) {
  const Eigen::Vector2d A = cam.to_cam(a), B = cam.to_cam(b);
  if (A.y() < kNear && B.y() < kNear) return;
  Eigen::Vector2d Ac = A, Bc = B;
  if (Ac.y() < kNear) Ac = A + (B - A) * ((kNear - A.y()) / (B.y() - A.y()));
  if (Bc.y() < kNear) Bc = B + (A - B) * ((kNear - B.y()) / (A.y() - B.y()));
  const double ua = o.cx + o.fx * Ac.x() / Ac.y(), ub = o.cx + o.fx * Bc.x() / Bc.y();
  const int u0 = std::max(0, static_cast<int>(std::ceil(std::min(ua, ub) - 1e-9)));
  const int u1 = std::min(o.width - 1, static_cast<int>(std::floor(std::max(ua, ub) + 1e-9)));
  const Eigen::Vector2d D = B - A;
  for (int u = u0; u <= u1; ++u) {
    const double k = (u - o.cx) / o.fx;  // the column's ray: x = k z
    const double den = D.x() - k * D.y();
    if (std::abs(den) < 1e-12) continue;
    const double t = (k * A.y() - A.x()) / den;
    if (t < -1e-9 || t > 1 + 1e-9) continue;
    const double z = A.y() + t * D.y();
    if (z > kNear) hit(u, std::clamp(t, 0.0, 1.0), z, D);
  }
}

int light_fixed(double v) { return static_cast<int>(std::clamp(v * 256.0, 0.0, 65535.0)); }

// The mip level at which one pixel covers about one texel.
size_t mip_level(double texels_per_pixel, size_t levels) {
  size_t k = 0;
  while (texels_per_pixel >= 2.0 && k + 1 < levels) {
    texels_per_pixel /= 2;
    ++k;
  }
  return k;
}

uint8_t clamp_u8(int v) { return static_cast<uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v)); }

}  // namespace

Renderer::Renderer(const World& world, const CameraOptions& options, uint64_t seed)
    : world_(world), options_(options), seed_(seed) {
  std::vector<bool> used(world.textures.size(), false);
  used[0] = true;  // plain: featureless regions
  for (const Wall& w : world.walls) used[w.texture] = true;
  for (const Decal& d : world.decals) used[d.texture] = true;
  wall_textures_.resize(world.textures.size());
  const double ppm = options.wall_px_per_m;
  for (size_t i = 0; i < used.size(); ++i) {
    if (!used[i]) continue;
    const TextureSpec& spec = world.textures[i];
    wall_textures_[i] = build_mips(
        make_texture(spec, static_cast<int>(std::round(spec.period_m * ppm)),
                     static_cast<int>(std::round(world.wall_height_m * ppm)), ppm));
    // Column-major: an image column walks down one texture column, texel after texel.
    for (TextureImage& level : wall_textures_[i]) {
      std::vector<uint8_t> t(level.rgb.size());
      for (int y = 0; y < level.height; ++y)
        for (int x = 0; x < level.width; ++x)
          for (int k = 0; k < 3; ++k)
            t[(static_cast<size_t>(x) * level.height + y) * 3 + k] =
                level.rgb[(static_cast<size_t>(y) * level.width + x) * 3 + k];
      level.rgb = std::move(t);
    }
  }
  for (auto [index, out] : {std::pair{world.floor_texture, &floor_},
                            std::pair{world.ceiling_texture, &ceiling_}}) {
    const TextureSpec& spec = world.textures[index];
    *out = build_mips(make_texture(spec, kFloorTexels, kFloorTexels, kFloorTexels / spec.period_m));
  }
  std::mt19937_64 rng(splitmix(seed ^ 0x6e6f697365ULL));
  std::normal_distribution<double> gauss(0.0, 1.0);
  color_noise_.resize(kColorNoise + 4);
  for (auto& n : color_noise_)
    n = static_cast<int8_t>(std::clamp(std::round(options.noise_sigma * gauss(rng)), -127.0, 127.0));
  unit_noise_.resize(kUnitNoise);
  for (auto& n : unit_noise_) n = static_cast<float>(gauss(rng));
  const size_t w = static_cast<size_t>(options.width);
  zw_.resize(w);
  zo_.resize(w);
  wall_of_.resize(w);
  occ_of_.resize(w);
  s_of_.resize(w);
  cos_w_.resize(w);
  cos_o_.resize(w);
  hit_.resize(w);
}

CameraIntrinsics Renderer::intrinsics() const {
  return {options_.fx, options_.fy, options_.cx, options_.cy, options_.width, options_.height};
}

void Renderer::cast_walls(const Pose2& camera) {
  const CamFrame cam(camera);
  std::fill(zw_.begin(), zw_.end(), kInf);
  std::fill(wall_of_.begin(), wall_of_.end(), -1);
  for (size_t i = 0; i < world_.walls.size(); ++i) {
    const Wall& wall = world_.walls[i];
    raster_segment(cam, options_, wall.a, wall.b,
                   [&](int u, double t, double z, const Eigen::Vector2d& D) {
                     if (z >= zw_[u]) return;
                     const double k = (u - options_.cx) / options_.fx;
                     zw_[u] = static_cast<float>(z);
                     wall_of_[u] = static_cast<int>(i);
                     s_of_[u] = static_cast<float>(t * D.norm());
                     cos_w_[u] = static_cast<float>(std::abs(D.x() - k * D.y()) /
                                                    (D.norm() * std::sqrt(1 + k * k)));
                   });
  }
  for (int u = 0; u < options_.width; ++u) {
    const double k = (u - options_.cx) / options_.fx;
    hit_[u] = cam.o + static_cast<double>(zw_[u]) * (cam.f + k * cam.r);
  }
}

void Renderer::cast_occluders(const Pose2& camera, const std::vector<PlacedBox>& occluders) {
  const CamFrame cam(camera);
  std::fill(zo_.begin(), zo_.end(), kInf);
  std::fill(occ_of_.begin(), occ_of_.end(), -1);
  for (size_t i = 0; i < occluders.size(); ++i) {
    const PlacedBox& b = occluders[i];
    // Depth along its heading, width across it: a person walking.
    const Eigen::Vector2d ax(std::cos(b.yaw), std::sin(b.yaw)), ay(-ax.y(), ax.x());
    const Eigen::Vector2d hx = ax * (b.size.y() / 2), hy = ay * (b.size.x() / 2);
    const Eigen::Vector2d corners[4] = {b.center + hx + hy, b.center - hx + hy,
                                        b.center - hx - hy, b.center + hx - hy};
    for (int f = 0; f < 4; ++f) {
      raster_segment(cam, options_, corners[f], corners[(f + 1) % 4],
                     [&](int u, double, double z, const Eigen::Vector2d& D) {
                       if (z >= zo_[u]) return;
                       const double k = (u - options_.cx) / options_.fx;
                       zo_[u] = static_cast<float>(z);
                       occ_of_[u] = static_cast<int>(i);
                       cos_o_[u] = static_cast<float>(std::abs(D.x() - k * D.y()) /
                                                      (D.norm() * std::sqrt(1 + k * k)));
                     });
    }
  }
}

void Renderer::render(const Pose2& camera, double gain, const std::vector<PlacedBox>& occluders,
                      uint64_t frame_index, uint8_t* rgb, uint16_t* depth) {
  cast_walls(camera);
  cast_occluders(camera, occluders);
  occluders_ = occluders;
  if (options_.bgr)
    fill<true>(camera, gain, frame_index, rgb, depth);
  else
    fill<false>(camera, gain, frame_index, rgb, depth);
}

// Long by design: a column pass and the per-pixel loop share the frame's lighting, range and
// noise terms, and the pixel loop is the renderer's hot path.
template <bool kBgr>
void Renderer::fill(const Pose2& camera, double gain, uint64_t frame_index, uint8_t* rgb,
                    uint16_t* depth) {
  const CameraOptions& o = options_;
  const int W = o.width, H = o.height;
  const double ch = o.height_m, hw = world_.wall_height_m;
  const CamFrame cam(camera);
  const auto light = [&](double cos_inc, double z) {
    const double q = z / o.falloff_m;
    return gain * (o.ambient + (1 - o.ambient) * cos_inc) / (1 + q * q);
  };
  const auto sigma_mm = [&](double z) {
    const double d = z - 0.4;
    return static_cast<float>(1000.0 * (o.depth_noise_a + o.depth_noise_b * d * d));
  };
  const auto in_range = [&](double z) { return z >= o.min_range_m && z <= o.max_range_m; };
  const bool any_featureless = !world_.featureless.empty();

  cols_.resize(W);
  for (int u = 0; u < W; ++u) {
    Column c;
    const float z = zw_[u];
    if (wall_of_[u] >= 0) {
      const Wall& wall = world_.walls[wall_of_[u]];
      int tex = wall.texture;
      double s = wall.offset_m + s_of_[u];
      const Eigen::Vector2d& p = hit_[u];
      if (any_featureless && is_featureless(world_, p)) {
        tex = 0;
      } else {
        for (const Decal& d : world_.decals)
          if (d.box.contains(p)) {
            tex = d.texture;
            s = (p - d.origin).dot(d.along);
            break;
          }
      }
      const MipChain& chain = wall_textures_[tex];
      const TextureImage& t =
          chain[mip_level(z * chain[0].px_per_m / o.fx, chain.size())];
      c.top = static_cast<int>(std::ceil(o.cy - (hw - ch) * o.fy / z));
      c.bot = static_cast<int>(std::floor(o.cy + ch * o.fy / z));
      c.tw = t.width;
      c.th = t.height;
      const long tx = static_cast<long>(std::floor(s * t.px_per_m));
      c.tx = static_cast<int>(((tx % t.width) + t.width) % t.width);
      c.tex = t.rgb.data() + static_cast<size_t>(c.tx) * t.height * 3;  // its texture column
      c.ty_a = static_cast<float>((hw - ch - o.cy * z / o.fy) * t.px_per_m);
      c.ty_b = static_cast<float>(z / o.fy * t.px_per_m);
      c.shade = light_fixed(light(cos_w_[u], z));
      const bool ok = in_range(z) && cos_w_[u] >= o.grazing_cos;
      c.dmm = ok ? z * 1000.0f : 0.0f;
      c.sig = sigma_mm(z);
    }
    if (occ_of_[u] >= 0 && zo_[u] < z) {
      const float zo = zo_[u];
      const double oh = occluders_[occ_of_[u]].size.z();
      c.otop = static_cast<int>(std::ceil(o.cy - (oh - ch) * o.fy / zo));
      c.obot = static_cast<int>(std::floor(o.cy + ch * o.fy / zo));
      const double sh = light(cos_o_[u], zo);
      for (int k = 0; k < 3; ++k)
        c.ocolor[k] = static_cast<int>(std::clamp(occluders_[occ_of_[u]].color[k] * sh, 0.0, 255.0));
      c.odmm = in_range(zo) && cos_o_[u] >= o.grazing_cos ? zo * 1000.0f : 0.0f;
      c.osig = sigma_mm(zo);
    }
    cols_[u] = c;
  }

  std::mt19937_64 frame_rng(splitmix(seed_ ^ splitmix(frame_index + 1)));
  const size_t cn_off = frame_rng() % kColorNoise, un_off = frame_rng() % kUnitNoise;
  const int8_t* cn = color_noise_.data();
  const float* un = unit_noise_.data();
  const int r_i = kBgr ? 2 : 0, b_i = kBgr ? 0 : 2;
  const TextureImage& plain = wall_textures_[0][0];

  for (int v = 0; v < H; ++v) {
    // The floor (below the horizon) or ceiling plane seen by this row.
    const bool is_floor = v > o.cy;
    const double dv = std::abs(v - o.cy);
    const double zr =
        dv < 1e-9 ? 1e4 : std::min(1e4, (is_floor ? ch : hw - ch) * o.fy / dv);
    const MipChain& chain = is_floor ? floor_ : ceiling_;
    // Footprint of a pixel on the plane: across the row and (larger) down the rows.
    const double across = zr * chain[0].px_per_m / o.fx;
    const double down = across * zr / (is_floor ? ch : hw - ch);
    const TextureImage& plane = chain[mip_level(std::sqrt(across * down), chain.size())];
    const int fmask = plane.width - 1;  // square, power of two
    const int row_shade = light_fixed(light(is_floor ? 0.8 : 0.6, zr));
    const bool row_ok = in_range(zr) && (is_floor ? ch : hw - ch) /
                                                std::sqrt(zr * zr + ch * ch) >= o.grazing_cos;
    const float row_dmm = row_ok ? static_cast<float>(zr * 1000.0) : 0.0f;
    const float row_sig = sigma_mm(zr);
    const double ppm = plane.px_per_m;
    // World point of column u: base + u * step (the row's line on the plane).
    const Eigen::Vector2d base = cam.o + zr * (cam.f - (o.cx / o.fx) * cam.r);
    const Eigen::Vector2d step = (zr / o.fx) * cam.r;
    const double bias = static_cast<double>(1 << 20);  // keeps texel indices positive
    double px = base.x() * ppm + bias, py = base.y() * ppm + bias;
    const double sx = step.x() * ppm, sy = step.y() * ppm;
    const uint8_t* plane_px = plane.rgb.data();

    uint8_t* out = rgb + static_cast<size_t>(v) * W * 3;
    uint16_t* dout = depth + static_cast<size_t>(v) * W;
    const size_t pix0 = static_cast<size_t>(v) * W;
    for (int u = 0; u < W; ++u, px += sx, py += sy) {
      const Column& c = cols_[u];
      const size_t pix = pix0 + u;
      const int8_t* n = cn + ((cn_off + pix * 3) & (kColorNoise - 1));
      const float dn = un[(un_off + pix) & (kUnitNoise - 1)];
      int r, g, b;
      float dmm, sig;
      if (v >= c.otop && v <= c.obot) {
        r = c.ocolor[0];
        g = c.ocolor[1];
        b = c.ocolor[2];
        dmm = c.odmm;
        sig = c.osig;
      } else if (v >= c.top && v <= c.bot) {
        int ty = static_cast<int>(c.ty_a + v * c.ty_b);
        ty = ty < 0 ? 0 : (ty >= c.th ? c.th - 1 : ty);
        const uint8_t* t = c.tex + ty * 3;
        r = (t[0] * c.shade) >> 8;
        g = (t[1] * c.shade) >> 8;
        b = (t[2] * c.shade) >> 8;
        dmm = c.dmm;
        sig = c.sig;
      } else {
        const uint8_t* t;
        if (any_featureless &&
            is_featureless(world_, Eigen::Vector2d((px - bias) / ppm, (py - bias) / ppm)))
          t = plain.rgb.data();
        else
          t = plane_px + ((static_cast<size_t>(static_cast<long>(py) & fmask) * plane.width +
                           (static_cast<long>(px) & fmask)) *
                          3);
        r = (t[0] * row_shade) >> 8;
        g = (t[1] * row_shade) >> 8;
        b = (t[2] * row_shade) >> 8;
        dmm = row_dmm;
        sig = row_sig;
      }
      uint8_t* p = out + u * 3;
      p[r_i] = clamp_u8(r + n[0]);
      p[1] = clamp_u8(g + n[1]);
      p[b_i] = clamp_u8(b + n[2]);
      if (dmm > 0) {
        const float d = dmm + sig * dn + 0.5f;
        dout[u] = static_cast<uint16_t>(d < 1.0f ? 1.0f : (d > 65535.0f ? 65535.0f : d));
      } else {
        dout[u] = 0;
      }
    }
  }
}

}  // namespace wisp::sim
