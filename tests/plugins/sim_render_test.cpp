// The simulator's camera: depth agrees with the analytic distance to a wall and to the floor,
// holes appear beyond the range limit, a dark stretch is dark, an occluder stands in front,
// frames are filled as the API documents, and exported files are byte-identical run to run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "loader.hpp"
#include "sim_test_support.hpp"
#include "wisp/source.hpp"

namespace wisp {
namespace {

using test::make_sim;
using test::kWorlds;

namespace fs = std::filesystem;

RgbdFrame first_frame(Source& sim) {
  while (auto s = sim.next())
    if (const auto* f = s->as<RgbdFrame>()) return *f;
  ADD_FAILURE() << "no frame";
  return {};
}

uint16_t depth_at(const RgbdFrame& f, int u, int v) {
  uint16_t d;
  std::memcpy(&d, f.depth.data->data() + 2 * (static_cast<size_t>(v) * f.depth.width + u), 2);
  return d;
}

double mean_intensity(const RgbdFrame& f) {
  double sum = 0;
  for (uint8_t b : *f.color.data) sum += b;
  return sum / f.color.data->size();
}

struct TempDir {
  fs::path path = fs::temp_directory_path() /
                  ("wisp_sim_render_" + std::to_string(::getpid()) + "_" + std::to_string(++n));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
    return (path / name).string();
  }
  static inline int n = 0;
};

// The robot starts at (0, 0) facing +x; the camera is 1 m above the floor, fx = fy = 525.
const char* kStartAtOrigin = "  waypoints: [[0, 0], [10, 0]]\nrobot: {laps: 1, max_duration_s: 1}\n";

TEST(SimRender, FrameCarriesFormatsAndIntrinsics) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto sim = make_sim(loader, "world: {file: " + kWorlds + "corridor.yaml, waypoints: [[8, 5.2], "
                      "[30, 5.2]]}\ncamera: {enabled: true}\nrobot: {max_duration_s: 1}\n");
  const RgbdFrame f = first_frame(*sim);
  EXPECT_EQ(f.color.format, PixelFormat::kRgb8);
  EXPECT_EQ(f.depth.format, PixelFormat::kDepth16);
  EXPECT_DOUBLE_EQ(f.depth.depth_unit_m, 0.001);
  EXPECT_EQ(f.color.width, 640);
  EXPECT_EQ(f.color.height, 480);
  EXPECT_EQ(f.color.data->size(), f.color.raw_size());
  EXPECT_EQ(f.depth.data->size(), f.depth.raw_size());
  EXPECT_EQ(f.intrinsics.width, 640);
  EXPECT_DOUBLE_EQ(f.intrinsics.fx, 525);
  EXPECT_DOUBLE_EQ(f.intrinsics.cx, 319.5);
  // Stream rates as declared: 15 frames a second.
  size_t frames = 1;
  while (auto s = sim->next()) frames += s->as<RgbdFrame>() != nullptr;
  EXPECT_EQ(frames, 16u);  // t = 0, 1/15, ..., 1
}

TEST(SimRender, DepthMatchesTheAnalyticDistanceToASlantedWallAndTheFloor) {
  TempDir dir;
  const std::string world = dir.file("wall.yaml", "walls:\n  - {points: [[2, -3], [4, 3]]}\n");
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto sim = make_sim(loader, "world:\n  file: " + world + "\n" + kStartAtOrigin +
                      "camera: {enabled: true}\n");
  const RgbdFrame f = first_frame(*sim);
  const double fx = 525, cx = 319.5, cy = 239.5;
  int checked = 0;
  for (int u = 0; u < 640; u += 8) {
    // Column ray x = k z (x to the right, i.e. −y) meets the wall (2, −3) + s (2, 6).
    const double k = (u - cx) / fx;
    const double s = (3 - 2 * k) / (6 + 2 * k);
    const double z = 2 + 2 * s;
    const double sigma = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
    double sum = 0;
    int n = 0;
    for (int v = 140; v <= 340; v += 4) {
      const double d = depth_at(f, u, v) / 1000.0;
      EXPECT_NEAR(d, z, 5 * sigma + 0.001) << "u=" << u << " v=" << v;
      sum += d;
      ++n;
    }
    EXPECT_NEAR(sum / n, z, 1.5 * sigma + 0.001) << "u=" << u;  // the noise is zero-mean
    ++checked;
  }
  EXPECT_EQ(checked, 80);
  // Below the wall's foot the floor: z = h fy / (v − cy).
  for (int v : {440, 460, 479}) {
    const double z = 1.0 * 525 / (v - cy);
    const double sigma = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
    EXPECT_NEAR(depth_at(f, 320, v) / 1000.0, z, 5 * sigma + 0.001) << v;
  }
}

TEST(SimRender, DepthHasHolesBeyondTheMaximumRange) {
  TempDir dir;
  const std::string world = dir.file("wall.yaml", "walls:\n  - {points: [[3, -5], [3, 5]]}\n");
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto sim = make_sim(loader, "world:\n  file: " + world + "\n" + kStartAtOrigin +
                      "camera: {enabled: true, max_range_m: 2.5}\n");
  const RgbdFrame f = first_frame(*sim);
  EXPECT_EQ(depth_at(f, 320, 240), 0);               // the wall at 3 m: too far
  EXPECT_GT(depth_at(f, 320, 479), 2000);            // the floor at 2.28 m: seen
  EXPECT_LT(depth_at(f, 320, 479), 2500);
}

TEST(SimRender, DarkStretchIsDarkAndTheSamePlaceLitIsNot) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  const std::string rest = ", waypoints: [[25, 15.8], [12, 15.8]]}\ncamera: {enabled: true}\n"
                           "robot: {max_duration_s: 0.5}\n";
  auto dark = make_sim(loader, "world: {file: " + kWorlds + "corridor_dark.yaml" + rest);
  auto lit = make_sim(loader, "world: {file: " + kWorlds + "corridor.yaml" + rest);
  const double dark_mean = mean_intensity(first_frame(*dark));
  const double lit_mean = mean_intensity(first_frame(*lit));
  EXPECT_LT(dark_mean, 8.0);
  EXPECT_GT(lit_mean, 60.0);
}

TEST(SimRender, OccluderStandsInFrontOfTheCamera) {
  TempDir dir;
  const std::string world = dir.file(
      "occ.yaml", "walls:\n  - {points: [[4, -5], [4, 5]]}\n"
                  "occluders:\n  - {path: [[1.5, 0.3], [1.5, -0.3]], frame: robot, from_s: 0, "
                  "to_s: 10}\n");
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto sim = make_sim(loader, "world:\n  file: " + world + "\n" + kStartAtOrigin +
                      "camera: {enabled: true}\n");
  const RgbdFrame f = first_frame(*sim);
  // The box walks across the view, so its width (0.5 m) lies along the view: centred 1.5 m
  // ahead and 0.3 m to the left, its front face is at 1.25 m.
  const int u_box = static_cast<int>(319.5 - 525 * 0.3 / 1.25);
  EXPECT_NEAR(depth_at(f, u_box, 240) / 1000.0, 1.25, 0.02);
  EXPECT_NEAR(depth_at(f, 600, 240) / 1000.0, 4.0, 0.08);  // beside it, the wall
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SimRender, SameSeedGivesByteIdenticalExportedFiles) {
  TempDir a, b;
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  for (const TempDir* d : {&a, &b}) {
    auto sim = make_sim(loader, "world: {file: " + kWorlds + "corridor_occlusion.yaml}\n"
                        "camera: {enabled: true}\nwifi: {enabled: true}\n"
                        "robot: {max_duration_s: 1.5}\nexport: {dir: " + d->path.string() + "/out}\n");
    sim->start();
    while (sim->next()) {
    }
    sim->stop();
  }
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a.path / "out")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a.path / "out");
    ASSERT_TRUE(fs::exists(b.path / "out" / rel)) << rel;
    EXPECT_EQ(slurp(e.path()), slurp(b.path / "out" / rel)) << rel;
    ++files;
  }
  EXPECT_EQ(files, 10u + 2 * 23u);  // 10 documented files + 23 frames of rgb and depth
  for (const char* f : {"rgb.txt", "depth.txt", "groundtruth.txt", "wifi.csv", "odometry.csv",
                        "aps.csv", "world.yaml", "world.svg", "contact_sheet.png", "range.csv"})
    EXPECT_TRUE(fs::exists(a.path / "out" / f)) << f;
  const std::string rgb_txt = slurp(a.path / "out" / "rgb.txt");
  EXPECT_NE(rgb_txt.find("\n0.066667 rgb/0.066667.png\n"), std::string::npos) << rgb_txt;
  EXPECT_EQ(slurp(a.path / "out" / "aps.csv").find("02:00:00:00:00:00,"),
            slurp(a.path / "out" / "aps.csv").find('\n') + 1);
}

}  // namespace
}  // namespace wisp
