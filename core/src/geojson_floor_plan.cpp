// ILC's geojson_map.json as a FloorPlan: every ring of every polygon (the floor outline, the
// shops, the voids) becomes walls, longitude/latitude mapped linearly from the bounding box of
// all features onto floor_info.json's width x height (x east, y north, metres), which puts
// all 699 waypoints of site1 F2 inside the outline (shared/data/README.md).
#include "geojson_floor_plan.hpp"

#include <nlohmann/json.hpp>

#include "wisp/error.hpp"
#include "wisp/limits.hpp"

namespace wisp {
namespace {

nlohmann::json read_json(const std::string& path, const char* what) {
  // The limit of every whole-file read (README, "Resource limits"); regular files only.
  std::string text;
  const std::string problem = read_input_file(path, &text, kMaxInputFileBytes);
  if (!problem.empty()) throw DataError(path + ": " + problem + " (the " + what + ")");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw DataError(path + ": byte " + std::to_string(e.byte) + ": malformed JSON in the " +
                    what + " (" + e.what() + ")");
  }
}

using Ring = std::vector<Eigen::Vector2d>;

// The rings of a Polygon or MultiPolygon geometry, in longitude/latitude.
void collect_rings(const nlohmann::json& geometry, const std::string& path, size_t feature,
                   std::vector<Ring>& rings) {
  auto fail = [&](const std::string& m) {
    throw DataError(path + ": features[" + std::to_string(feature) + "]: " + m);
  };
  if (!geometry.is_object() || !geometry.contains("type") || !geometry.contains("coordinates"))
    fail("expected a geometry with type and coordinates");
  const std::string type = geometry["type"].is_string() ? geometry["type"].get<std::string>() : "";
  auto ring_of = [&](const nlohmann::json& r) {
    if (!r.is_array()) fail("expected a ring: a list of [longitude, latitude] points");
    Ring out;
    for (const auto& p : r) {
      if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
        fail("expected a point [longitude, latitude]");
      out.emplace_back(p[0].get<double>(), p[1].get<double>());
    }
    rings.push_back(std::move(out));
  };
  const auto& c = geometry["coordinates"];
  if (type == "Polygon") {
    for (const auto& r : c) ring_of(r);
  } else if (type == "MultiPolygon") {
    for (const auto& poly : c)
      for (const auto& r : poly) ring_of(r);
  } else {
    fail("expected a Polygon or MultiPolygon, found '" + type + "'");
  }
}

}  // namespace

std::vector<std::vector<std::vector<Eigen::Vector2d>>> load_geojson_features(
    const std::string& path, const std::string& floor_info_path) {
  const nlohmann::json info = read_json(floor_info_path, "floor_info.json");
  if (!info.contains("map_info") || !info["map_info"].contains("width") ||
      !info["map_info"].contains("height") || !info["map_info"]["width"].is_number() ||
      !info["map_info"]["height"].is_number())
    throw DataError(floor_info_path + ": expected {\"map_info\": {\"height\": H, \"width\": W}}");
  const double width = info["map_info"]["width"].get<double>();
  const double height = info["map_info"]["height"].get<double>();
  if (!(width > 0) || !(height > 0))
    throw DataError(floor_info_path + ": expected a positive width and height, found " +
                    std::to_string(width) + " x " + std::to_string(height));
  const nlohmann::json g = read_json(path, "GeoJSON floor plan");
  if (!g.is_object() || !g.contains("features") || !g["features"].is_array())
    throw DataError(path + ": expected a GeoJSON FeatureCollection with a features list");
  std::vector<std::vector<Ring>> features;
  for (size_t i = 0; i < g["features"].size(); ++i) {
    const auto& f = g["features"][i];
    if (!f.is_object() || !f.contains("geometry"))
      throw DataError(path + ": features[" + std::to_string(i) + "]: expected a geometry");
    features.emplace_back();
    collect_rings(f["geometry"], path, i, features.back());
  }
  Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (const auto& rings : features)
    for (const Ring& r : rings)
      for (const auto& p : r) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
  if (!(hi.x() > lo.x()) || !(hi.y() > lo.y()))
    throw DataError(path + ": the features span no area (expected polygons around a floor)");
  const Eigen::Vector2d scale(width / (hi.x() - lo.x()), height / (hi.y() - lo.y()));
  for (auto& rings : features)
    for (Ring& r : rings)
      for (auto& p : r) p = (p - lo).cwiseProduct(scale);
  return features;
}

FloorPlan load_geojson_floor_plan(const std::string& path, const std::string& floor_info_path,
                                  double default_loss_db) {
  std::vector<WallSegment> walls;
  for (const auto& rings : load_geojson_features(path, floor_info_path))
    for (const Ring& r : rings)
      for (size_t k = 0; k + 1 < r.size(); ++k)
        if ((r[k + 1] - r[k]).norm() >= 1e-6) walls.push_back({r[k], r[k + 1], -1.0});
  return FloorPlan(std::move(walls), default_loss_db);
}

}  // namespace wisp
