#pragma once
// The RGB-D camera. Walls are vertical and the optical axis horizontal, so a view is rendered
// by casting one ray per image column in the plan (the nearest wall and occluder of that
// column), then filling each row from that column's hit or from the floor/ceiling plane.
// Colour: nearest-texel texture × shading (ambient + Lambert, distance falloff, light gain)
// + sensor noise. Depth: the z distance in millimetres + Kinect-like noise growing with range,
// 0 (a hole) beyond the range limits or where the surface is seen at a grazing angle.
#include <cstdint>
#include <vector>

#include "lighting.hpp"
#include "texture.hpp"
#include "wisp/sample.hpp"
#include "world.hpp"

namespace wisp::sim {

struct CameraOptions {
  int width = 640, height = 480;                   ///< pixels
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;  ///< pinhole intrinsics, pixels
  double height_m = 1.0;        ///< optical centre above the floor
  double min_range_m = 0.4;     ///< depth holes nearer than this
  double max_range_m = 8.0;     ///< depth holes further than this
  double noise_sigma = 2.0;     ///< colour noise, intensity levels (0-255)
  double depth_noise_a = 0.0012;  ///< depth std σ(z) = a + b (z − 0.4 m)², metres
  double depth_noise_b = 0.0019;  ///< (Nguyen, Izadi & Lovell 2012, Kinect v1)
  double grazing_cos = 0.15;    ///< depth holes where |cos(incidence)| is below this
  double ambient = 0.45;        ///< share of light that does not depend on the incidence
  double falloff_m = 12.0;      ///< light falls to half at this distance
  bool bgr = false;             ///< colour byte order B G R instead of R G B
  double wall_px_per_m = 200;   ///< wall texture resolution, texels a metre
};

class Renderer {
 public:
  Renderer(const World& world, const CameraOptions& options, uint64_t seed);

  /// Renders the view from plan pose `camera` (its heading is the optical axis) into `rgb`
  /// (width·height·3 bytes) and `depth` (width·height uint16, mm). `frame_index` picks the
  /// noise, so a frame is the same whatever was rendered before it.
  void render(const Pose2& camera, double gain, const std::vector<PlacedBox>& occluders,
              uint64_t frame_index, uint8_t* rgb, uint16_t* depth);

  CameraIntrinsics intrinsics() const;
  const CameraOptions& options() const { return options_; }

 private:
  // What one image column shows: its wall (or occluder) span of rows, texture and light.
  struct Column {
    int top = 1, bot = 0, tw = 1, tx = 0, th = 1, shade = 0;
    const uint8_t* tex = nullptr;
    float ty_a = 0, ty_b = 0, dmm = 0, sig = 0;
    int otop = 1, obot = 0, ocolor[3] = {0, 0, 0};
    float odmm = 0, osig = 0;
  };
  void cast_walls(const Pose2& camera);
  void cast_occluders(const Pose2& camera, const std::vector<PlacedBox>& occluders);
  template <bool kBgr>
  void fill(const Pose2& camera, double gain, uint64_t frame_index, uint8_t* rgb,
            uint16_t* depth);

  const World& world_;
  CameraOptions options_;
  uint64_t seed_;
  std::vector<MipChain> wall_textures_;  ///< by World::textures index, column-major; empty if unused
  MipChain floor_, ceiling_;
  std::vector<int8_t> color_noise_;  ///< σ-scaled normal draws, intensity levels
  std::vector<float> unit_noise_;    ///< standard normal draws
  // Per-column scratch of the current frame.
  std::vector<float> zw_, zo_;       ///< wall, occluder z; +inf when none
  std::vector<int> wall_of_, occ_of_;
  std::vector<float> s_of_, cos_w_, cos_o_;
  std::vector<Eigen::Vector2d> hit_;
  std::vector<PlacedBox> occluders_;
  std::vector<Column> cols_;
};

}  // namespace wisp::sim
