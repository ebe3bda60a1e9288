#pragma once
// Surface textures as texel images: procedural patterns drawn from a seed (speckle noise,
// tiles, posters, doors, plain) or a picture file. The renderer samples them nearest-texel.
#include <cstdint>
#include <vector>

#include "world.hpp"

namespace wisp::sim {

struct TextureImage {
  int width = 0, height = 0;  ///< texels; a wall texture's row 0 is at the ceiling
  double px_per_m = 256;      ///< texels per metre, both axes
  std::vector<uint8_t> rgb;   ///< row-major R G B
  const uint8_t* row(int y) const { return rgb.data() + static_cast<size_t>(y) * width * 3; }
};

/// A texture and its mip levels: level k is level 0 shrunk 2^k times (box filter), so a far
/// surface samples about one texel a pixel (no aliasing, and it stays in cache).
using MipChain = std::vector<TextureImage>;
MipChain build_mips(TextureImage base);

/// Draws `spec` as a width_px × height_px image of px_per_m texels a metre. The pattern is
/// periodic along x (it tiles seamlessly); for floors and ceilings along y too.
TextureImage make_texture(const TextureSpec& spec, int width_px, int height_px, double px_per_m);

}  // namespace wisp::sim
