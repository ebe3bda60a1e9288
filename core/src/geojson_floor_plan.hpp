#pragma once
// ILC's geojson_map.json (longitude/latitude polygons) as a FloorPlan in metres.
#include <string>
#include <vector>

#include "wisp/floor_plan.hpp"

namespace wisp {

/// Every polygon ring of the FeatureCollection becomes walls (losing `default_loss_db` each),
/// its coordinates mapped linearly from their bounding box onto floor_info.json's
/// width x height. Malformed files are DataErrors naming the file (and the byte or feature).
FloorPlan load_geojson_floor_plan(const std::string& path, const std::string& floor_info_path,
                                  double default_loss_db);

/// The features' polygon rings in metres, as the walls above are: one list of rings a feature
/// (ILC: the first is the floor outline, the others shops).
std::vector<std::vector<std::vector<Eigen::Vector2d>>> load_geojson_features(
    const std::string& path, const std::string& floor_info_path);

}  // namespace wisp
