#pragma once
// Helpers of the codec tests: codecs made through the loader (as a run makes them), real depth
// frames read with codec_png, and synthetic worst-case images.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "loader.hpp"
#include "wisp/codec.hpp"
#include "wisp/config.hpp"

namespace wisp::test {

/// A codec plugin configured from YAML text (a map, or "" for the defaults).
inline PluginHandle<Codec> make_codec(const std::string& name, const std::string& yaml = "") {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  const FoundPlugin& found = loader.find(name, PluginKind::kCodec);
  ConfigNode node = yaml.empty() ? ConfigNode{} : parse_config_string(yaml, "test");
  if (node.is_null()) node.kind = ConfigNode::Kind::kMap;
  found.descriptor->schema().validate(node, "codecs[0]");
  auto root = std::make_shared<ConfigNode>(node);
  return loader.create<Codec>(found, Config(root, root.get(), "codecs[0]", 1));
}

inline Image depth_image(int w, int h, std::vector<uint16_t> px, double unit = 0.001) {
  Image img;
  img.width = w;
  img.height = h;
  img.format = PixelFormat::kDepth16;
  img.depth_unit_m = unit;
  auto bytes = std::make_shared<std::vector<uint8_t>>(px.size() * 2);
  std::copy_n(reinterpret_cast<const uint8_t*>(px.data()), bytes->size(), bytes->begin());
  img.data = bytes;
  return img;
}

inline std::vector<uint16_t> pixels_of(const Image& img) {
  std::vector<uint16_t> px(img.data->size() / 2);
  std::copy_n(img.data->data(), px.size() * 2, reinterpret_cast<uint8_t*>(px.data()));
  return px;
}

inline Image encoded_bytes(std::vector<uint8_t> bytes, const std::string& encoding) {
  Image img;
  img.encoding = encoding;
  img.format = PixelFormat::kDepth16;
  img.data = std::make_shared<std::vector<uint8_t>>(std::move(bytes));
  return img;
}

/// Reads a file into an encoded Image (a PNG file is the png codec's encoded form).
inline Image read_encoded_file(const std::string& path, const std::string& encoding) {
  std::ifstream f(path, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return encoded_bytes(std::move(bytes), encoding);
}

/// Paths of the real depth frames in shared/data (sorted), or empty when absent.
inline std::vector<std::string> real_depth_frames(bool seven_scenes_only = false) {
  namespace fs = std::filesystem;
  std::vector<std::string> paths;
  const fs::path dir = fs::path(WISP_DATA_DIR) / "rgbd" / "7scenes";
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.size() > 10 && name.substr(name.size() - 10) == ".depth.png")
        paths.push_back(e.path().string());
    }
  std::sort(paths.begin(), paths.end());
  const fs::path tum = fs::path(WISP_DATA_DIR) / "rgbd" / "tum-frame" / "TUM_depth.png";
  if (!seven_scenes_only && fs::exists(tum)) paths.push_back(tum.string());
  return paths;
}

/// Synthetic depth images that stress a codec: name, pixels.
inline std::vector<std::pair<std::string, std::vector<uint16_t>>> synthetic_depth(size_t n,
                                                                                  uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::pair<std::string, std::vector<uint16_t>>> out;
  std::vector<uint16_t> v(n);
  for (auto& p : v) p = static_cast<uint16_t>(rng());
  out.emplace_back("random", v);
  out.emplace_back("all_zero", std::vector<uint16_t>(n, 0));
  out.emplace_back("all_max", std::vector<uint16_t>(n, 65535));
  for (size_t i = 0; i < n; ++i) v[i] = i % 2 ? 65535 : 0;
  out.emplace_back("alternating_0_max", v);
  for (size_t i = 0; i < n; ++i) v[i] = i % 2 ? 65535 : 1;
  out.emplace_back("alternating_1_max", v);
  for (size_t i = 0; i < n; ++i) v[i] = i % 3 ? static_cast<uint16_t>(rng() | 1) : 0;
  out.emplace_back("random_with_holes", v);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<uint16_t>(1000 + (i % 640) + (i / 640));
  out.emplace_back("ramp", v);
  return out;
}

}  // namespace wisp::test
