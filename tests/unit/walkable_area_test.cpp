// Where a walker can stand: inside a plan's outline and outside its shops, read from ILC's
// geojson_map.json; a YAML wall plan says nothing (everywhere).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "wisp/walkable_area.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

struct PlanDir {
  PlanDir() : path(fs::temp_directory_path() / ("wisp_walkable_" + std::to_string(::getpid()))) {
    fs::create_directories(path);
  }
  ~PlanDir() { fs::remove_all(path); }
  fs::path path;
};

TEST(WalkableArea, IsInsideTheOutlineAndOutsideEveryShop) {
  PlanDir dir;
  // Longitude/latitude 0..2 x 0..1 onto 20 m x 10 m: an L-shaped outline (the north-east
  // quarter is outside it) with one shop, and a second shop holding a courtyard (a hole).
  std::ofstream(dir.path / "floor_info.json") << R"({"map_info": {"height": 10, "width": 20}})";
  std::ofstream(dir.path / "geojson_map.json") << R"({"type": "FeatureCollection", "features": [
    {"geometry": {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 0.5], [1, 0.5], [1, 1], [0, 1], [0, 0]]]}},
    {"geometry": {"type": "Polygon", "coordinates": [[[0.2, 0.2], [0.4, 0.2], [0.4, 0.4], [0.2, 0.4], [0.2, 0.2]]]}},
    {"geometry": {"type": "MultiPolygon", "coordinates": [[[[1.2, 0.05], [1.8, 0.05], [1.8, 0.45], [1.2, 0.45], [1.2, 0.05]],
                                                          [[1.4, 0.15], [1.6, 0.15], [1.6, 0.35], [1.4, 0.35], [1.4, 0.15]]]]}}]})";
  const WalkableArea area = load_walkable_area((dir.path / "geojson_map.json").string());
  ASSERT_TRUE(area.bounded());
  EXPECT_EQ(area.obstacle_count(), 2u);
  EXPECT_TRUE(area.contains({1.0, 1.0}));     // corridor by the south-west corner
  EXPECT_TRUE(area.contains({7.0, 8.0}));     // the L's northern arm
  EXPECT_FALSE(area.contains({15.0, 8.0}));   // the north-east quarter, off the outline
  EXPECT_FALSE(area.contains({3.0, 3.0}));    // inside the first shop
  EXPECT_FALSE(area.contains({13.0, 2.0}));   // inside the second shop
  EXPECT_TRUE(area.contains({15.0, 2.5}));    // its courtyard
  EXPECT_FALSE(area.contains({-1.0, 5.0}));   // off the floor
}

TEST(WalkableArea, AWallPlanIsEverywhere) {
  PlanDir dir;
  std::ofstream(dir.path / "plan.yaml") << "walls:\n  - {points: [[0, 0], [10, 0]]}\n";
  const WalkableArea area = load_walkable_area((dir.path / "plan.yaml").string());
  EXPECT_FALSE(area.bounded());
  EXPECT_TRUE(area.contains({1e6, -1e6}));
}

TEST(WalkableArea, IlcsWaypointsStandOnTheFloorButElevenInShopEntrances) {
  const fs::path dir = fs::path(WISP_DATA_DIR) / "wifi/ilc-site1-F2";
  if (!fs::exists(dir / "geojson_map.json")) GTEST_SKIP() << dir << " is absent (shared data)";
  const WalkableArea area = load_walkable_area((dir / "geojson_map.json").string());
  // shared/data/README.md: all 699 waypoints inside the outline, 11 inside shop polygons.
  int waypoints = 0, walkable = 0;
  for (const auto& walk : fs::directory_iterator(dir / "path_data_files")) {
    std::ifstream in(walk.path());
    std::string line;
    while (std::getline(in, line)) {
      if (line.find("TYPE_WAYPOINT") == std::string::npos) continue;
      double t, x, y;
      char type[32];
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf %31s %lf %lf", &t, type, &x, &y), 4);
      ++waypoints;
      walkable += area.contains({x, y});
    }
  }
  EXPECT_EQ(waypoints, 699);
  EXPECT_EQ(walkable, 699 - 11);
}

}  // namespace
}  // namespace wisp
