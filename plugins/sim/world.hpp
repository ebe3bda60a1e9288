#pragma once
// The simulated world: a floor plan of vertical walls (plan polylines, metres), the textures
// that cover them, light regions, featureless stretches, look-alike decals, moving occluders
// and the WiFi access points. Loaded from a YAML file (see README.md, "World file"); every
// random choice (generated APs, texture patterns) derives from the seed handed to load_world.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "wisp/config.hpp"
#include "wisp/geometry.hpp"

namespace wisp::sim {

/// An axis-aligned rectangle of the plan.
struct Box2 {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();
  bool contains(const Eigen::Vector2d& p) const {
    return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
  }
};

/// A closed interval of run time, seconds; the default covers all time.
struct TimeWindow {
  double from_s = -std::numeric_limits<double>::infinity();
  double to_s = std::numeric_limits<double>::infinity();
  bool contains(double t) const { return t >= from_s && t <= to_s; }
};

/// How a surface looks. Procedural kinds are drawn from `seed`, so two surfaces naming the
/// same texture look identical (the way to build look-alike places).
struct TextureSpec {
  std::string name;
  std::string kind = "noise";  ///< plain | noise | tiles | posters | doors | image
  Eigen::Vector3d color{180, 180, 180};  ///< base colour, RGB 0..255
  double contrast = 0.5;                 ///< 0 (flat) .. 1 (full range)
  double scale_m = 0.25;                 ///< size of the pattern's elements
  double period_m = 8.0;                 ///< the pattern repeats every period_m along a wall
  std::string file;                      ///< kind image: PNG/JPEG, stretched over one period
  uint64_t seed = 0;
};

/// One straight piece of wall, from a to b, full height.
struct Wall {
  Eigen::Vector2d a, b;
  int texture = 0;        ///< index into World::textures
  double offset_m = 0;    ///< texture coordinate at a (walls sharing an offset look alike)
  double loss_db = -1;    ///< radio attenuation of one crossing; < 0: the run's default
};

/// A region where the camera's light gain differs (a dark stretch: gain ≈ 0.02).
struct LightRegion {
  Box2 box;
  TimeWindow when;
  double gain = 1.0;
};

/// Walls seen inside `box` wear `texture`, with the texture coordinate measured from
/// `origin` along `along`: two decals with the same texture make two identical places.
struct Decal {
  Box2 box;
  int texture = 0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d along = Eigen::Vector2d::UnitX();
};

/// A person-sized box walking back and forth along `path` during `when`; in the robot's frame
/// (x ahead, y left) when robot_frame, so it always crosses in front of the camera.
struct Occluder {
  Eigen::Vector3d size{0.5, 0.4, 1.8};  ///< width across its path, depth, height, metres
  std::vector<Eigen::Vector2d> path;
  bool robot_frame = false;
  TimeWindow when;
  double speed_mps = 1.0;
  Eigen::Vector3d color{60, 70, 140};
};

/// A WiFi access point. Identity is the BSSID ("02:00:00:xx:xx:xx" from its index).
struct AccessPoint {
  std::string bssid, ssid;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double p0_dbm = -40;       ///< received power at d0 = 1 m
  double eta = 2.0;          ///< path-loss exponent
  double frequency_mhz = 2412;
};

struct World {
  double wall_height_m = 2.6;
  std::vector<TextureSpec> textures;  ///< index 0 is always "plain" (featureless surfaces)
  int floor_texture = 0, ceiling_texture = 0;
  std::vector<Wall> walls;
  std::vector<LightRegion> lights;
  std::vector<Box2> featureless;  ///< walls, floor and ceiling inside render plain
  std::vector<Decal> decals;
  std::vector<Occluder> occluders;
  std::vector<AccessPoint> aps;
  /// The world as YAML, with defaults filled in and generated APs listed (for world.yaml).
  std::string yaml;

  /// Index of the texture called `name`, or -1.
  int texture_index(const std::string& name) const;
  /// Bounding box of the walls (and APs inside the building); zero box when empty.
  Box2 bounds() const;
};

/// BSSID of AP number `index`: "02:00:00:xx:xx:xx" (locally administered, deterministic).
std::string bssid_of(size_t index);

/// The schema of the world file's top level; per-element schemas are documented in README.md.
Schema world_schema();

/// Loads a world file. Problems are ConfigErrors naming file:line:column.
World load_world_file(const std::string& path, uint64_t seed);
/// Loads a world from a parsed tree (a map); `path` names it in messages.
World load_world(ConfigNode tree, const std::string& path, uint64_t seed);
/// The world with no walls and no APs: the open plane of the 2-D range simulator.
World empty_world(uint64_t seed);

}  // namespace wisp::sim
