#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "wisp/error.hpp"
#include "wisp/floor_plan.hpp"

namespace wisp::sim {
namespace {

// Per-element schemas: each list item of the world file is validated against one, so a typo
// in a wall or an AP is reported with its file:line:column and a "did you mean".
Schema texture_schema() {
  Schema s;
  s.require("name", ValueType::kString, "", "Name that walls, floor and ceiling refer to.");
  s.add("kind", ValueType::kEnum, "noise", "",
        "plain (one colour, no features), noise (multi-scale speckle), tiles (grid with grout), "
        "posters (noise with framed pictures), doors (wall with doors), image (a file).")
      .one_of({"plain", "noise", "tiles", "posters", "doors", "image"});
  s.add("color", ValueType::kDoubleList, "[180, 180, 180]", "RGB 0-255", "Base colour.")
      .range(0, 255);
  s.add("contrast", ValueType::kDouble, "0.5", "", "Pattern contrast, 0 flat .. 1 full range.")
      .range(0, 1);
  s.add("scale_m", ValueType::kDouble, "0.25", "m", "Size of the pattern's elements.")
      .range(0.01, 10);
  s.add("period_m", ValueType::kDouble, "8", "m", "The pattern repeats every period_m.")
      .range(0.5, 64);
  s.optional("file", ValueType::kPath, "", "kind image: picture stretched over one period.");
  s.optional("seed", ValueType::kInt, "",
             "Pattern seed; default derived from the run seed and the name.");
  return s;
}

Schema wall_schema() {
  Schema s;
  s.require("points", ValueType::kList, "m", "Polyline [[x, y], ...], at least 2 points.");
  s.add("closed", ValueType::kBool, "false", "", "Joins the last point back to the first.");
  s.add("texture", ValueType::kString, "wall", "", "Texture name of both faces.");
  s.optional("offset_m", ValueType::kDouble, "m",
             "Texture coordinate at the first point; default: a different one per polyline, "
             "so walls sharing a texture do not look alike unless asked to.");
  s.add("loss_db", ValueType::kDouble, "-1", "dB",
        "Radio attenuation of one crossing; -1: the run's wifi.wall_loss_db.")
      .range(-1, 100);
  return s;
}

Schema box_schema(const std::string& what) {
  Schema s;
  s.require("box", ValueType::kDoubleList, "m", "[x_min, y_min, x_max, y_max] of the " + what);
  return s;
}

Schema light_schema() {
  Schema s = box_schema("region");
  s.add("gain", ValueType::kDouble, "0.02", "", "Camera light gain inside (1 = normal).")
      .range(0, 10);
  s.optional("from_s", ValueType::kDouble, "s", "Start of the time window (default: always).");
  s.optional("to_s", ValueType::kDouble, "s", "End of the time window (default: always).");
  return s;
}

Schema decal_schema() {
  Schema s = box_schema("decal");
  s.require("texture", ValueType::kString, "", "Texture worn by walls seen inside the box.");
  s.optional("origin", ValueType::kDoubleList, "m",
             "[x, y] where the texture coordinate is 0; default the box's min corner.");
  s.add("along", ValueType::kDoubleList, "[1, 0]", "",
        "Direction [ux, uy] in which the texture coordinate grows.");
  return s;
}

Schema occluder_schema() {
  Schema s;
  s.require("path", ValueType::kList, "m", "Polyline [[x, y], ...] walked back and forth.");
  s.add("frame", ValueType::kEnum, "world", "",
        "world: path in world coordinates; robot: in the robot frame (x ahead, y left).")
      .one_of({"world", "robot"});
  s.add("size", ValueType::kDoubleList, "[0.5, 0.4, 1.8]", "m", "Width, depth, height.")
      .range(0.01, 10);
  s.add("speed_mps", ValueType::kDouble, "1.0", "m/s", "Walking speed.").range(0.01, 10);
  s.optional("from_s", ValueType::kDouble, "s", "First moment it is there (default: always).");
  s.optional("to_s", ValueType::kDouble, "s", "Last moment it is there (default: always).");
  s.add("color", ValueType::kDoubleList, "[60, 70, 140]", "RGB 0-255", "Colour.").range(0, 255);
  return s;
}

Schema ap_schema() {
  Schema s;
  s.require("position", ValueType::kDoubleList, "m", "[x, y, z] of the antenna.");
  s.add("p0_dbm", ValueType::kDouble, "-40", "dBm", "Received power at d0 = 1 m.")
      .range(-120, 30);
  s.add("eta", ValueType::kDouble, "2.0", "", "Path-loss exponent.").range(0.5, 8);
  s.add("frequency_mhz", ValueType::kDouble, "2412", "MHz", "Channel centre frequency.")
      .range(100, 100000);
  s.add("ssid", ValueType::kString, "", "", "Network name (default wisp-<index>).");
  return s;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

ConfigNode scalar_node(const std::string& text) {
  ConfigNode n;
  n.kind = ConfigNode::Kind::kScalar;
  n.scalar = text;
  return n;
}

ConfigNode number_list(std::initializer_list<double> values) {
  ConfigNode n;
  n.kind = ConfigNode::Kind::kSequence;
  for (double v : values) n.items.push_back(scalar_node(fmt(v)));
  return n;
}

Eigen::Vector2d point_of(const Config& c, const std::string& key) {
  const auto v = c.get_doubles(key);
  if (v.size() != 2) c.fail(key, "expected [x, y], found " + std::to_string(v.size()) + " numbers");
  return {v[0], v[1]};
}

Box2 box_of(const Config& c) {
  const auto v = c.get_doubles("box");
  if (v.size() != 4 || v[2] < v[0] || v[3] < v[1])
    c.fail("box", "expected [x_min, y_min, x_max, y_max] with min <= max");
  return {{v[0], v[1]}, {v[2], v[3]}};
}

TimeWindow window_of(const Config& c) {
  TimeWindow w;
  if (c.has("from_s")) w.from_s = c.get_double("from_s");
  if (c.has("to_s")) w.to_s = c.get_double("to_s");
  return w;
}

Eigen::Vector3d color_of(const Config& c, const std::string& key) {
  const auto v = c.get_doubles(key);
  if (v.size() != 3) c.fail(key, "expected [r, g, b]");
  return {v[0], v[1], v[2]};
}

void validate_items(ConfigNode& tree, const std::string& key, const Schema& schema,
                    const std::string& path) {
  ConfigNode* list = tree.find(key);
  if (!list) return;
  for (size_t i = 0; i < list->items.size(); ++i)
    schema.validate(list->items[i], path + "." + key + "[" + std::to_string(i) + "]");
}

TextureSpec builtin_texture(const std::string& name, uint64_t seed) {
  TextureSpec t;
  t.name = name;
  t.seed = derive_seed(seed, "texture:" + name);
  if (name == "plain") {
    t.kind = "plain";
    t.color = {196, 192, 184};
  } else if (name == "floor") {
    t.kind = "tiles";
    t.color = {120, 110, 100};
    t.contrast = 0.15;
    t.scale_m = 0.5;
    t.period_m = 4;
  } else if (name == "ceiling") {
    t.kind = "plain";
    t.color = {225, 225, 220};
    t.period_m = 4;
  } else {  // "wall"
    t.kind = "noise";
    t.color = {190, 180, 160};
  }
  return t;
}

// Frequencies of 2.4 GHz channels 1, 6, 11 and 5 GHz channels 36..64.
double channel_frequency(bool five_ghz, std::mt19937_64& rng) {
  if (five_ghz) return 5180 + 20 * std::uniform_int_distribution<int>(0, 7)(rng);
  static constexpr double k24[] = {2412, 2437, 2462};
  return k24[std::uniform_int_distribution<int>(0, 2)(rng)];
}

double round_to(double v, double step) { return std::round(v / step) * step; }

// A few strong APs inside the building and many weak ones around it: neighbours' networks
// heard through walls, as in an office floor (the paper's site saw ~300).
void generate_aps(const Config& c, const Box2& building, uint64_t seed,
                  std::vector<AccessPoint>& aps) {
  const int count = static_cast<int>(c.get_int("ap_field.count"));
  if (count == 0) return;
  const int strong = std::min<int>(count, static_cast<int>(c.get_int("ap_field.strong")));
  const double far = c.get_double("ap_field.far_m");
  const auto sp0 = c.get_doubles("ap_field.strong_p0_dbm");
  const auto wp0 = c.get_doubles("ap_field.weak_p0_dbm");
  const auto eta = c.get_doubles("ap_field.eta");
  if (sp0.size() != 2 || wp0.size() != 2 || eta.size() != 2)
    c.fail("ap_field", "strong_p0_dbm, weak_p0_dbm and eta are [min, max] ranges");
  const double five = c.get_double("ap_field.band5_fraction");
  const double z = c.get_double("ap_field.height_m");
  std::mt19937_64 rng(derive_seed(seed, "ap_field"));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  for (int i = 0; i < count; ++i) {
    AccessPoint ap;
    const bool is_strong = i < strong;
    Box2 area = building;
    if (!is_strong) {
      area.lo.array() -= far;
      area.hi.array() += far;
    }
    const double x = in(area.lo.x(), area.hi.x());
    const double y = in(area.lo.y(), area.hi.y());
    ap.position = {round_to(x, 0.01), round_to(y, 0.01), z};
    ap.p0_dbm = round_to(is_strong ? in(sp0[0], sp0[1]) : in(wp0[0], wp0[1]), 0.1);
    ap.eta = round_to(in(eta[0], eta[1]), 0.01);
    ap.frequency_mhz = channel_frequency(u01(rng) < five, rng);
    aps.push_back(ap);
  }
}

}  // namespace

int World::texture_index(const std::string& name) const {
  for (size_t i = 0; i < textures.size(); ++i)
    if (textures[i].name == name) return static_cast<int>(i);
  return -1;
}

Box2 World::bounds() const {
  if (walls.empty()) return {};
  Box2 b{walls[0].a, walls[0].a};
  for (const Wall& w : walls) {
    b.lo = b.lo.cwiseMin(w.a).cwiseMin(w.b);
    b.hi = b.hi.cwiseMax(w.a).cwiseMax(w.b);
  }
  return b;
}

std::string bssid_of(size_t index) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "02:00:00:%02x:%02x:%02x",
                static_cast<unsigned>((index >> 16) & 0xff),
                static_cast<unsigned>((index >> 8) & 0xff), static_cast<unsigned>(index & 0xff));
  return buf;
}

Schema world_schema() {
  Schema s;
  s.add("height_m", ValueType::kDouble, "2.6", "m", "Wall height (floor at 0, ceiling here).")
      .range(0.5, 20);
  s.add("floor_texture", ValueType::kString, "floor", "", "Texture of the floor.");
  s.add("ceiling_texture", ValueType::kString, "ceiling", "", "Texture of the ceiling.");
  s.add("textures", ValueType::kList, "[]", "",
        "Texture definitions (name, kind, color, contrast, scale_m, period_m, file, seed); "
        "built in: plain, wall, floor, ceiling.");
  s.add("walls", ValueType::kList, "[]", "",
        "Wall polylines (points, closed, texture, offset_m, loss_db).");
  s.add("lights", ValueType::kList, "[]", "",
        "Light regions (box, gain, from_s, to_s): the camera's gain while inside.");
  s.add("featureless", ValueType::kList, "[]", "",
        "Regions (box) whose walls, floor and ceiling render plain.");
  s.add("decals", ValueType::kList, "[]", "",
        "Texture overrides (box, texture, origin, along) for look-alike places.");
  s.add("occluders", ValueType::kList, "[]", "",
        "Moving boxes (path, frame, size, speed_mps, from_s, to_s, color).");
  s.add("aps", ValueType::kList, "[]", "",
        "Access points (position [x, y, z], p0_dbm, eta, frequency_mhz, ssid).");
  s.add("ap_field.count", ValueType::kInt, "0", "", "APs generated in addition to `aps`.")
      .range(0, 100000);
  s.add("ap_field.strong", ValueType::kInt, "6", "",
        "How many of them are strong and inside the building; the rest are weak and spread "
        "over the building grown by far_m.")
      .range(0, 100000);
  s.add("ap_field.far_m", ValueType::kDouble, "30", "m", "Margin around the building for weak APs.")
      .range(0, 1000);
  s.add("ap_field.strong_p0_dbm", ValueType::kDoubleList, "[-38, -30]", "dBm", "P(d0) range.");
  s.add("ap_field.weak_p0_dbm", ValueType::kDoubleList, "[-55, -40]", "dBm", "P(d0) range.");
  s.add("ap_field.eta", ValueType::kDoubleList, "[1.8, 2.8]", "", "Path-loss exponent range.");
  s.add("ap_field.band5_fraction", ValueType::kDouble, "0.5", "", "Share of 5 GHz APs.")
      .range(0, 1);
  s.add("ap_field.height_m", ValueType::kDouble, "2.5", "m", "Antenna height of generated APs.")
      .range(0, 100);
  return s;
}

World empty_world(uint64_t seed) {
  ConfigNode tree;
  tree.kind = ConfigNode::Kind::kMap;
  return load_world(std::move(tree), "world", seed);
}

World load_world_file(const std::string& path, uint64_t seed) {
  return load_world(load_config_file(path), path, seed);
}

World load_world(ConfigNode tree, const std::string& path, uint64_t seed) {
  if (tree.is_null()) tree.kind = ConfigNode::Kind::kMap;
  if (!tree.is_map()) throw ConfigError(tree.location.str() + ": " + path + ": expected a map");
  world_schema().validate(tree, path, {"include", "description"});
  validate_items(tree, "textures", texture_schema(), path);
  validate_items(tree, "walls", wall_schema(), path);
  validate_items(tree, "lights", light_schema(), path);
  validate_items(tree, "featureless", box_schema("featureless region"), path);
  validate_items(tree, "decals", decal_schema(), path);
  validate_items(tree, "occluders", occluder_schema(), path);
  validate_items(tree, "aps", ap_schema(), path);

  auto root = std::make_shared<const ConfigNode>(tree);
  const Config c(root, root.get(), path, seed);
  World w;
  w.wall_height_m = c.get_double("height_m");

  for (const char* name : {"plain", "wall", "floor", "ceiling"})
    w.textures.push_back(builtin_texture(name, seed));
  for (const Config& t : c.items("textures")) {
    TextureSpec spec;
    spec.name = t.get_string("name");
    spec.kind = t.get_string("kind");
    spec.color = color_of(t, "color");
    spec.contrast = t.get_double("contrast");
    spec.scale_m = t.get_double("scale_m");
    spec.period_m = t.get_double("period_m");
    if (spec.kind == "image") {
      if (!t.has("file")) t.fail("file", "kind image needs a file");
      spec.file = t.get_path("file");
    }
    spec.seed = t.has("seed") ? static_cast<uint64_t>(t.get_int("seed"))
                              : derive_seed(seed, "texture:" + spec.name);
    const int existing = w.texture_index(spec.name);
    if (existing == 0) t.fail("name", "'plain' is reserved for featureless surfaces");
    if (existing > 0)
      w.textures[existing] = spec;  // redefines a built-in (or an earlier definition)
    else
      w.textures.push_back(spec);
  }
  auto texture_ref = [&](const Config& where, const std::string& key) {
    const std::string name = where.get_string(key);
    const int i = w.texture_index(name);
    if (i < 0) where.fail(key, "no texture named '" + name + "'");
    return i;
  };
  w.floor_texture = texture_ref(c, "floor_texture");
  w.ceiling_texture = texture_ref(c, "ceiling_texture");

  const auto wall_items = c.items("walls");
  for (size_t i = 0; i < wall_items.size(); ++i) {
    const Config& wc = wall_items[i];
    auto pts = points_of(wc, "points");
    if (wc.get_bool("closed")) pts.push_back(pts.front());
    const int tex = texture_ref(wc, "texture");
    // Golden-ratio offsets: polylines sharing a texture show different parts of it.
    double s = wc.has("offset_m")
                   ? wc.get_double("offset_m")
                   : std::fmod(0.6180339887 * (i + 1), 1.0) * w.textures[tex].period_m;
    for (size_t k = 0; k + 1 < pts.size(); ++k) {
      const double len = (pts[k + 1] - pts[k]).norm();
      if (len < 1e-9) continue;
      w.walls.push_back({pts[k], pts[k + 1], tex, s, wc.get_double("loss_db")});
      s += len;
    }
  }
  for (const Config& l : c.items("lights"))
    w.lights.push_back({box_of(l), window_of(l), l.get_double("gain")});
  for (const Config& f : c.items("featureless")) w.featureless.push_back(box_of(f));
  for (const Config& d : c.items("decals")) {
    Decal decal;
    decal.box = box_of(d);
    decal.texture = texture_ref(d, "texture");
    decal.origin = d.has("origin") ? point_of(d, "origin") : decal.box.lo;
    decal.along = point_of(d, "along");
    if (decal.along.norm() < 1e-9) d.fail("along", "expected a non-zero direction");
    decal.along.normalize();
    w.decals.push_back(decal);
  }
  for (const Config& o : c.items("occluders")) {
    Occluder occ;
    occ.path = points_of(o, "path");
    occ.robot_frame = o.get_string("frame") == "robot";
    const auto size = o.get_doubles("size");
    if (size.size() != 3) o.fail("size", "expected [width, depth, height]");
    occ.size = {size[0], size[1], size[2]};
    occ.speed_mps = o.get_double("speed_mps");
    occ.when = window_of(o);
    occ.color = color_of(o, "color");
    w.occluders.push_back(occ);
  }
  for (const Config& a : c.items("aps")) {
    AccessPoint ap;
    const auto p = a.get_doubles("position");
    if (p.size() != 3) a.fail("position", "expected [x, y, z]");
    ap.position = {p[0], p[1], p[2]};
    ap.p0_dbm = a.get_double("p0_dbm");
    ap.eta = a.get_double("eta");
    ap.frequency_mhz = a.get_double("frequency_mhz");
    ap.ssid = a.get_string("ssid");
    w.aps.push_back(ap);
  }
  generate_aps(c, w.bounds(), seed, w.aps);
  for (size_t i = 0; i < w.aps.size(); ++i) {
    w.aps[i].bssid = bssid_of(i);
    if (w.aps[i].ssid.empty()) w.aps[i].ssid = "wisp-" + std::to_string(i);
  }

  // world.yaml: the same world, self-contained (generated APs written out, no generator).
  ConfigNode out = tree;
  out.erase("include");
  out.erase("ap_field");
  ConfigNode aps;
  aps.kind = ConfigNode::Kind::kSequence;
  for (const AccessPoint& ap : w.aps) {
    ConfigNode n;
    n.set("position", number_list({ap.position.x(), ap.position.y(), ap.position.z()}));
    n.set("p0_dbm", scalar_node(fmt(ap.p0_dbm)));
    n.set("eta", scalar_node(fmt(ap.eta)));
    n.set("frequency_mhz", scalar_node(fmt(ap.frequency_mhz)));
    n.set("ssid", scalar_node(ap.ssid));
    aps.items.push_back(std::move(n));
  }
  out.set("aps", std::move(aps));
  w.yaml = to_yaml(out);
  return w;
}

}  // namespace wisp::sim
