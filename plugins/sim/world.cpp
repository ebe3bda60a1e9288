#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>

#include "wisp/error.hpp"
#include "wisp/floor_plan.hpp"
#include "wisp/option_binding.hpp"

namespace wisp::sim {
namespace {

template <typename Vector>
std::vector<double> list_of(const Vector& v) {
  return {v.data(), v.data() + v.size()};
}

// One list item of the world file, declared once: each item is validated against its
// binding's schema, so a typo in a wall or an AP is reported with its file:line:column and a
// "did you mean", and read through the same binding. The defaults are the world's structs'.
struct TextureItem {
  TextureSpec spec;
  std::vector<double> color = list_of(TextureSpec{}.color);
  std::optional<std::string> file;
  std::optional<int64_t> seed;
};

const OptionBinding<TextureItem>& texture_binding() {
  using T = TextureItem;
  static const auto b = OptionBinding<T>()
      .text("name", "Name that walls, floor and ceiling refer to.",
            [](T& t) -> std::string& { return t.spec.name; })
      .required()
      .choice("kind", {"plain", "noise", "tiles", "posters", "doors", "image"},
              "plain (one colour, no features), noise (multi-scale speckle), tiles (grid with "
              "grout), posters (noise with framed pictures), doors (wall with doors), image (a "
              "file).",
              [](T& t) -> std::string& { return t.spec.kind; })
      .numbers("color", "RGB 0-255", "Base colour.",
               [](T& t) -> std::vector<double>& { return t.color; })
      .range(0, 255)
      .number("contrast", "", 0, 1, "Pattern contrast, 0 flat .. 1 full range.",
              [](T& t) -> double& { return t.spec.contrast; })
      .number("scale_m", "m", 0.01, 10, "Size of the pattern's elements.",
              [](T& t) -> double& { return t.spec.scale_m; })
      .number("period_m", "m", 0.5, 64, "The pattern repeats every period_m.",
              [](T& t) -> double& { return t.spec.period_m; })
      .optional_path("file", "kind image: picture stretched over one period.",
                     [](T& t) -> std::optional<std::string>& { return t.file; })
      .optional_integer("seed", "", "Pattern seed; default derived from the run seed and the name.",
                        [](T& t) -> std::optional<int64_t>& { return t.seed; });
  return b;
}

struct WallItem {
  bool closed = false;
  std::string texture = "wall";
  std::optional<double> offset_m;
  double loss_db = Wall{}.loss_db;
};

const OptionBinding<WallItem>& wall_binding() {
  using W = WallItem;
  static const auto b = OptionBinding<W>()
      .structured("points", ValueType::kList, "", "m",
                  "Polyline [[x, y], ...], at least 2 points.")
      .required()
      .flag("closed", "Joins the last point back to the first.",
            [](W& w) -> bool& { return w.closed; })
      .text("texture", "Texture name of both faces.", [](W& w) -> std::string& { return w.texture; })
      .optional_number("offset_m", "m",
                       "Texture coordinate at the first point; default: a different one per "
                       "polyline, so walls sharing a texture do not look alike unless asked to.",
                       [](W& w) -> std::optional<double>& { return w.offset_m; })
      .number("loss_db", "dB", -1, 100,
              "Radio attenuation of one crossing; -1: the run's wifi.wall_loss_db.",
              [](W& w) -> double& { return w.loss_db; });
  return b;
}

// The box every region-like item starts with; `what` names the region in its doc.
template <typename Item>
OptionBinding<Item> box_binding(const std::string& what) {
  return OptionBinding<Item>()
      .numbers("box", "m", "[x_min, y_min, x_max, y_max] of the " + what,
               [](Item& i) -> std::vector<double>& { return i.box; })
      .required();
}

struct BoxItem {
  std::vector<double> box;
};

struct LightItem {
  std::vector<double> box;
  double gain = 0.02;  ///< a light region is there to make a dark stretch
  std::optional<double> from_s, to_s;
};

const OptionBinding<LightItem>& light_binding() {
  using L = LightItem;
  static const auto b = box_binding<L>("region")
      .number("gain", "", 0, 10, "Camera light gain inside (1 = normal).",
              [](L& l) -> double& { return l.gain; })
      .optional_number("from_s", "s", "Start of the time window (default: always).",
                       [](L& l) -> std::optional<double>& { return l.from_s; })
      .optional_number("to_s", "s", "End of the time window (default: always).",
                       [](L& l) -> std::optional<double>& { return l.to_s; });
  return b;
}

struct DecalItem {
  std::vector<double> box;
  std::string texture;
  std::optional<std::vector<double>> origin;
  std::vector<double> along = list_of(Decal{}.along);
};

const OptionBinding<DecalItem>& decal_binding() {
  using D = DecalItem;
  static const auto b = box_binding<D>("decal")
      .text("texture", "Texture worn by walls seen inside the box.",
            [](D& d) -> std::string& { return d.texture; })
      .required()
      .optional_numbers("origin", "m",
                        "[x, y] where the texture coordinate is 0; default the box's min corner.",
                        [](D& d) -> std::optional<std::vector<double>>& { return d.origin; })
      .numbers("along", "", "Direction [ux, uy] in which the texture coordinate grows.",
               [](D& d) -> std::vector<double>& { return d.along; });
  return b;
}

struct OccluderItem {
  std::string frame = "world";
  std::vector<double> size = list_of(Occluder{}.size);
  double speed_mps = Occluder{}.speed_mps;
  std::optional<double> from_s, to_s;
  std::vector<double> color = list_of(Occluder{}.color);
};

const OptionBinding<OccluderItem>& occluder_binding() {
  using O = OccluderItem;
  static const auto b = OptionBinding<O>()
      .structured("path", ValueType::kList, "", "m",
                  "Polyline [[x, y], ...] walked back and forth.")
      .required()
      .choice("frame", {"world", "robot"},
              "world: path in world coordinates; robot: in the robot frame (x ahead, y left).",
              [](O& o) -> std::string& { return o.frame; })
      .numbers("size", "m", "Width, depth, height.",
               [](O& o) -> std::vector<double>& { return o.size; })
      .range(0.01, 10)
      .number("speed_mps", "m/s", 0.01, 10, "Walking speed.",
              [](O& o) -> double& { return o.speed_mps; })
      .written_as_decimal()
      .optional_number("from_s", "s", "First moment it is there (default: always).",
                       [](O& o) -> std::optional<double>& { return o.from_s; })
      .optional_number("to_s", "s", "Last moment it is there (default: always).",
                       [](O& o) -> std::optional<double>& { return o.to_s; })
      .numbers("color", "RGB 0-255", "Colour.", [](O& o) -> std::vector<double>& { return o.color; })
      .range(0, 255);
  return b;
}

struct ApItem {
  AccessPoint ap;
  std::vector<double> position;
};

const OptionBinding<ApItem>& ap_binding() {
  using A = ApItem;
  static const auto b = OptionBinding<A>()
      .numbers("position", "m", "[x, y, z] of the antenna.",
               [](A& a) -> std::vector<double>& { return a.position; })
      .required()
      .number("p0_dbm", "dBm", -120, 30, "Received power at d0 = 1 m.",
              [](A& a) -> double& { return a.ap.p0_dbm; })
      .number("eta", "", 0.5, 8, "Path-loss exponent.", [](A& a) -> double& { return a.ap.eta; })
      .written_as_decimal()
      .number("frequency_mhz", "MHz", 100, 100000, "Channel centre frequency.",
              [](A& a) -> double& { return a.ap.frequency_mhz; })
      .text("ssid", "Network name (default wisp-<index>).",
            [](A& a) -> std::string& { return a.ap.ssid; });
  return b;
}

// The world file's top level; its lists are read item by item through the bindings above.
struct ApField {
  int count = 0;
  int strong = 6;
  double far_m = 30;
  std::vector<double> strong_p0_dbm = {-38, -30}, weak_p0_dbm = {-55, -40};
  std::vector<double> eta = {1.8, 2.8};
  double band5_fraction = 0.5;
  double height_m = 2.5;
};

struct WorldItem {
  double height_m = World{}.wall_height_m;
  std::string floor_texture = "floor", ceiling_texture = "ceiling";
  ApField ap_field;
};

const OptionBinding<WorldItem>& world_binding() {
  using W = WorldItem;
  static const auto b = OptionBinding<W>()
      .number("height_m", "m", 0.5, 20, "Wall height (floor at 0, ceiling here).",
              [](W& w) -> double& { return w.height_m; })
      .text("floor_texture", "Texture of the floor.",
            [](W& w) -> std::string& { return w.floor_texture; })
      .text("ceiling_texture", "Texture of the ceiling.",
            [](W& w) -> std::string& { return w.ceiling_texture; })
      .structured("textures", ValueType::kList, "[]", "",
                  "Texture definitions (name, kind, color, contrast, scale_m, period_m, file, "
                  "seed); built in: plain, wall, floor, ceiling.")
      .structured("walls", ValueType::kList, "[]", "",
                  "Wall polylines (points, closed, texture, offset_m, loss_db).")
      .structured("lights", ValueType::kList, "[]", "",
                  "Light regions (box, gain, from_s, to_s): the camera's gain while inside.")
      .structured("featureless", ValueType::kList, "[]", "",
                  "Regions (box) whose walls, floor and ceiling render plain.")
      .structured("decals", ValueType::kList, "[]", "",
                  "Texture overrides (box, texture, origin, along) for look-alike places.")
      .structured("occluders", ValueType::kList, "[]", "",
                  "Moving boxes (path, frame, size, speed_mps, from_s, to_s, color).")
      .structured("aps", ValueType::kList, "[]", "",
                  "Access points (position [x, y, z], p0_dbm, eta, frequency_mhz, ssid).")
      .integer("ap_field.count", "", 0, 100000, "APs generated in addition to `aps`.",
               [](W& w) -> int& { return w.ap_field.count; })
      .integer("ap_field.strong", "", 0, 100000,
               "How many of them are strong and inside the building; the rest are weak and "
               "spread over the building grown by far_m.",
               [](W& w) -> int& { return w.ap_field.strong; })
      .number("ap_field.far_m", "m", 0, 1000, "Margin around the building for weak APs.",
              [](W& w) -> double& { return w.ap_field.far_m; })
      .numbers("ap_field.strong_p0_dbm", "dBm", "P(d0) range.",
               [](W& w) -> std::vector<double>& { return w.ap_field.strong_p0_dbm; })
      .numbers("ap_field.weak_p0_dbm", "dBm", "P(d0) range.",
               [](W& w) -> std::vector<double>& { return w.ap_field.weak_p0_dbm; })
      .numbers("ap_field.eta", "", "Path-loss exponent range.",
               [](W& w) -> std::vector<double>& { return w.ap_field.eta; })
      .number("ap_field.band5_fraction", "", 0, 1, "Share of 5 GHz APs.",
              [](W& w) -> double& { return w.ap_field.band5_fraction; })
      .number("ap_field.height_m", "m", 0, 100, "Antenna height of generated APs.",
              [](W& w) -> double& { return w.ap_field.height_m; });
  return b;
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

Eigen::Vector2d point_of(const Config& c, const std::string& key, const std::vector<double>& v) {
  if (v.size() != 2) c.fail(key, "expected [x, y], found " + std::to_string(v.size()) + " numbers");
  return {v[0], v[1]};
}

Box2 box_of(const Config& c, const std::vector<double>& v) {
  if (v.size() != 4 || v[2] < v[0] || v[3] < v[1])
    c.fail("box", "expected [x_min, y_min, x_max, y_max] with min <= max");
  return {{v[0], v[1]}, {v[2], v[3]}};
}

TimeWindow window_of(const std::optional<double>& from_s, const std::optional<double>& to_s) {
  TimeWindow w;
  if (from_s) w.from_s = *from_s;
  if (to_s) w.to_s = *to_s;
  return w;
}

Eigen::Vector3d color_of(const Config& c, const std::string& key, const std::vector<double>& v) {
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
void generate_aps(const Config& c, const ApField& field, const Box2& building, uint64_t seed,
                  std::vector<AccessPoint>& aps) {
  const int count = field.count;
  if (count == 0) return;
  const int strong = std::min<int>(count, field.strong);
  const double far = field.far_m;
  const auto& sp0 = field.strong_p0_dbm;
  const auto& wp0 = field.weak_p0_dbm;
  const auto& eta = field.eta;
  if (sp0.size() != 2 || wp0.size() != 2 || eta.size() != 2)
    c.fail("ap_field", "strong_p0_dbm, weak_p0_dbm and eta are [min, max] ranges");
  const double five = field.band5_fraction;
  const double z = field.height_m;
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

Schema world_schema() { return world_binding().schema(); }

World empty_world(uint64_t seed) {
  ConfigNode tree;
  tree.kind = ConfigNode::Kind::kMap;
  return load_world(std::move(tree), "world", seed);
}

World load_world_file(const std::string& path, uint64_t seed) {
  return load_world(load_config_file(path), path, seed);
}

namespace {

// The steps of load_world, in its order: each reads one list of the world file into `w`.

int texture_ref(const World& w, const Config& where, const std::string& key, const std::string& name) {
  const int i = w.texture_index(name);
  if (i < 0) where.fail(key, "no texture named '" + name + "'");
  return i;
}

void read_textures(const Config& c, uint64_t seed, World& w) {
  for (const char* name : {"plain", "wall", "floor", "ceiling"})
    w.textures.push_back(builtin_texture(name, seed));
  for (const Config& t : c.items("textures")) {
    const TextureItem item = texture_binding().read(t);
    TextureSpec spec = item.spec;
    spec.color = color_of(t, "color", item.color);
    if (spec.kind == "image") {
      if (!item.file) t.fail("file", "kind image needs a file");
      spec.file = *item.file;
    }
    spec.seed = item.seed ? static_cast<uint64_t>(*item.seed)
                          : derive_seed(seed, "texture:" + spec.name);
    const int existing = w.texture_index(spec.name);
    if (existing == 0) t.fail("name", "'plain' is reserved for featureless surfaces");
    if (existing > 0)
      w.textures[existing] = spec;  // redefines a built-in (or an earlier definition)
    else
      w.textures.push_back(spec);
  }
}

void read_walls(const Config& c, World& w) {
  const auto wall_items = c.items("walls");
  for (size_t i = 0; i < wall_items.size(); ++i) {
    const Config& wc = wall_items[i];
    const WallItem item = wall_binding().read(wc);
    auto pts = points_of(wc, "points");
    if (item.closed) pts.push_back(pts.front());
    const int tex = texture_ref(w, wc, "texture", item.texture);
    // Golden-ratio offsets: polylines sharing a texture show different parts of it.
    double s = item.offset_m ? *item.offset_m
                             : std::fmod(0.6180339887 * (i + 1), 1.0) * w.textures[tex].period_m;
    for (size_t k = 0; k + 1 < pts.size(); ++k) {
      const double len = (pts[k + 1] - pts[k]).norm();
      if (len < 1e-9) continue;
      w.walls.push_back({pts[k], pts[k + 1], tex, s, item.loss_db});
      s += len;
    }
  }
}

void read_decals(const Config& c, World& w) {
  for (const Config& d : c.items("decals")) {
    const DecalItem item = decal_binding().read(d);
    Decal decal;
    decal.box = box_of(d, item.box);
    decal.texture = texture_ref(w, d, "texture", item.texture);
    decal.origin = item.origin ? point_of(d, "origin", *item.origin) : decal.box.lo;
    decal.along = point_of(d, "along", item.along);
    if (decal.along.norm() < 1e-9) d.fail("along", "expected a non-zero direction");
    decal.along.normalize();
    w.decals.push_back(decal);
  }
}

void read_occluders(const Config& c, World& w) {
  for (const Config& o : c.items("occluders")) {
    const OccluderItem item = occluder_binding().read(o);
    Occluder occ;
    occ.path = points_of(o, "path");
    occ.robot_frame = item.frame == "robot";
    const auto& size = item.size;
    if (size.size() != 3) o.fail("size", "expected [width, depth, height]");
    occ.size = {size[0], size[1], size[2]};
    occ.speed_mps = item.speed_mps;
    occ.when = window_of(item.from_s, item.to_s);
    occ.color = color_of(o, "color", item.color);
    w.occluders.push_back(occ);
  }
}

// The listed APs, then the generated ones, each named by its index.
void read_aps(const Config& c, const WorldItem& top, uint64_t seed, World& w) {
  for (const Config& a : c.items("aps")) {
    const ApItem item = ap_binding().read(a);
    AccessPoint ap = item.ap;
    const auto& p = item.position;
    if (p.size() != 3) a.fail("position", "expected [x, y, z]");
    ap.position = {p[0], p[1], p[2]};
    w.aps.push_back(ap);
  }
  generate_aps(c, top.ap_field, w.bounds(), seed, w.aps);
  for (size_t i = 0; i < w.aps.size(); ++i) {
    w.aps[i].bssid = bssid_of(i);
    if (w.aps[i].ssid.empty()) w.aps[i].ssid = "wisp-" + std::to_string(i);
  }
}

// world.yaml: the same world, self-contained (generated APs written out, no generator).
std::string self_contained_yaml(ConfigNode out, const World& w) {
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
  return to_yaml(out);
}

}  // namespace

World load_world(ConfigNode tree, const std::string& path, uint64_t seed) {
  if (tree.is_null()) tree.kind = ConfigNode::Kind::kMap;
  if (!tree.is_map()) throw ConfigError(tree.location.str() + ": " + path + ": expected a map");
  world_schema().validate(tree, path, {"include", "description"});
  static const auto featureless_binding = box_binding<BoxItem>("featureless region");
  validate_items(tree, "textures", texture_binding().schema(), path);
  validate_items(tree, "walls", wall_binding().schema(), path);
  validate_items(tree, "lights", light_binding().schema(), path);
  validate_items(tree, "featureless", featureless_binding.schema(), path);
  validate_items(tree, "decals", decal_binding().schema(), path);
  validate_items(tree, "occluders", occluder_binding().schema(), path);
  validate_items(tree, "aps", ap_binding().schema(), path);

  auto root = std::make_shared<const ConfigNode>(tree);
  const Config c(root, root.get(), path, seed);
  const WorldItem top = world_binding().read(c);
  World w;
  w.wall_height_m = top.height_m;
  read_textures(c, seed, w);
  w.floor_texture = texture_ref(w, c, "floor_texture", top.floor_texture);
  w.ceiling_texture = texture_ref(w, c, "ceiling_texture", top.ceiling_texture);
  read_walls(c, w);
  for (const Config& l : c.items("lights")) {
    const LightItem item = light_binding().read(l);
    w.lights.push_back({box_of(l, item.box), window_of(item.from_s, item.to_s), item.gain});
  }
  for (const Config& f : c.items("featureless"))
    w.featureless.push_back(box_of(f, featureless_binding.read(f).box));
  read_decals(c, w);
  read_occluders(c, w);
  read_aps(c, top, seed, w);
  w.yaml = self_contained_yaml(tree, w);
  return w;
}

}  // namespace wisp::sim
