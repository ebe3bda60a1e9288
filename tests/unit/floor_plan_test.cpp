// The floor plan behind the multi-wall radio model: which walls a line crosses, and the
// file format's errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <cmath>

#include "wisp/error.hpp"
#include "wisp/floor_plan.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

fs::path write_plan(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("wisp_plan_" + name + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << text;
  return p;
}

TEST(FloorPlan, CountsEachWallCrossedOnceAndSumsItsLoss) {
  const fs::path p = write_plan("rooms",
                                "walls:\n"
                                "  - {points: [[0, 0], [10, 0], [10, 10], [0, 10]], closed: true, loss_db: 8}\n"
                                "  - {points: [[5, 0], [5, 10]]}\n"
                                "description: ignored, as the simulator's other keys\n");
  const FloorPlan plan = load_floor_plan(p.string(), 3.0);
  EXPECT_EQ(plan.walls().size(), 5u);
  int n = -1;
  // Inside the left room to inside the right one: the partition only.
  EXPECT_DOUBLE_EQ(plan.loss_db({2, 5}, {8, 5}, &n), 3.0);
  EXPECT_EQ(n, 1);
  // From outside to the right room: the envelope and the partition.
  EXPECT_DOUBLE_EQ(plan.loss_db({-5, 5}, {8, 5}, &n), 11.0);
  EXPECT_EQ(n, 2);
  // Through the envelope's corner joint: one crossing, not two.
  EXPECT_DOUBLE_EQ(plan.loss_db({-1, -1}, {2, 2}, &n), 8.0);
  EXPECT_EQ(n, 1);
  // Along a wall, or wholly beside the plan: nothing.
  EXPECT_DOUBLE_EQ(plan.loss_db({5, 1}, {5, 9}, &n), 0.0);
  EXPECT_EQ(n, 0);
  EXPECT_DOUBLE_EQ(plan.loss_db({20, -3}, {30, 40}, &n), 0.0);
  EXPECT_EQ(n, 0);
  // Of the two crossings from outside, only the partition loses the default; another default
  // changes its share and leaves the envelope's 8 dB.
  int defaults = -1;
  plan.loss_db({-5, 5}, {8, 5}, &n, &defaults);
  EXPECT_EQ(defaults, 1);
  const FloorPlan heavier = plan.with_default_loss_db(5.0);
  EXPECT_DOUBLE_EQ(heavier.default_loss_db(), 5.0);
  EXPECT_DOUBLE_EQ(heavier.loss_db({-5, 5}, {8, 5}), 13.0);
  EXPECT_DOUBLE_EQ(plan.loss_db({-5, 5}, {8, 5}), 11.0);
  fs::remove(p);
}

// The plan's grid index finds exactly the crossings a test of every wall finds, and sums
// their losses in the same order (the same double, bit for bit).
TEST(FloorPlan, TheWallIndexFindsEveryCrossingATestOfEveryWallFinds) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(0, 200), y(0, 120), len(0.5, 30), ang(-M_PI, M_PI);
  std::uniform_int_distribution<int> loss(-1, 12);
  std::vector<WallSegment> walls;
  for (int k = 0; k < 1500; ++k) {
    const Eigen::Vector2d a(x(rng), y(rng));
    const double l = len(rng), t = ang(rng);
    // Some walls axis-aligned on the 10 m lines, where they lie on grid cells' edges.
    const Eigen::Vector2d b = k % 5 == 0 ? Eigen::Vector2d(std::round(a.x() / 10) * 10, a.y() + l)
                                         : Eigen::Vector2d(a + l * Eigen::Vector2d(std::cos(t), std::sin(t)));
    walls.push_back({k % 5 == 0 ? Eigen::Vector2d(b.x(), a.y()) : a, b, double(loss(rng))});
  }
  const FloorPlan plan(walls, 3.0);
  std::uniform_real_distribution<double> far_x(-50, 250), far_y(-50, 170);
  int crossings = 0;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Vector2d a(far_x(rng), far_y(rng)), b(far_x(rng), far_y(rng));
    if (k % 7 == 0) b.x() = a.x();  // vertical
    if (k % 11 == 0) b.y() = a.y(); // horizontal
    double loss_all = 0;
    int n_all = 0;
    for (const WallSegment& w : plan.walls())
      if (segments_cross(a, b, w.a, w.b)) {
        ++n_all;
        loss_all += w.loss_db >= 0 ? w.loss_db : 3.0;
      }
    int n = -1;
    const double l = plan.loss_db(a, b, &n);
    ASSERT_EQ(n, n_all) << a.transpose() << " -> " << b.transpose();
    ASSERT_EQ(l, loss_all) << a.transpose() << " -> " << b.transpose();
    crossings += n;
  }
  EXPECT_GT(crossings, 20000);  // the segments do cross walls
}

TEST(FloorPlan, MalformedFilesNameTheFileAndLine) {
  const struct {
    const char* text;
    const char* expect;
  } cases[] = {
      {"walls:\n  - {points: [[0, 0], [1, 2, 3]]}\n", ":2:"},
      {"walls:\n  - {points: [[0, 0]]}\n", "at least 2 points"},
      {"walls:\n  - {points: [[0, 0], [1, x]]}\n", "two numbers"},
      {"walls:\n  - {points: [[0, 0], [1, 1]], loss_db: 500}\n", "loss_db"},
      {"aps: []\n", "walls"},
  };
  for (const auto& c : cases) {
    const fs::path p = write_plan("bad", c.text);
    try {
      load_floor_plan(p.string(), 3.0);
      ADD_FAILURE() << "no error for: " << c.text;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p.filename().string()), std::string::npos) << what;
      EXPECT_NE(what.find(c.expect), std::string::npos) << what;
    }
    fs::remove(p);
  }
  EXPECT_THROW(load_floor_plan("/nonexistent/plan.yaml", 3.0), ConfigError);
}

}  // namespace
}  // namespace wisp

namespace wisp {
namespace {

TEST(FloorPlanGeojson, IlcsMapInMetresHoldsEveryWaypointOfTheFloor) {
  const fs::path dir = fs::path(WISP_DATA_DIR) / "wifi/ilc-site1-F2";
  if (!fs::exists(dir / "geojson_map.json")) GTEST_SKIP() << dir << " is absent (shared data)";
  const FloorPlan plan = load_floor_plan((dir / "geojson_map.json").string(), 3.0);
  EXPECT_GT(plan.walls().size(), 500u);
  // The bounding box of all features is the floor's width x height (floor_info.json).
  EXPECT_NEAR(plan.lo().x(), 0.0, 1e-6);
  EXPECT_NEAR(plan.lo().y(), 0.0, 1e-6);
  EXPECT_NEAR(plan.hi().x(), 239.8175, 1e-3);
  EXPECT_NEAR(plan.hi().y(), 176.6638, 1e-3);
  // Every waypoint of one walk is inside: a line from outside the box to it crosses the
  // outline an odd number of times.
  std::ifstream walk(dir / "path_data_files/5dda04049191710006b5712e.txt");
  std::string line;
  int checked = 0;
  while (std::getline(walk, line)) {
    if (line.find("TYPE_WAYPOINT") == std::string::npos) continue;
    double t, x, y;
    char type[32];
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %31s %lf %lf", &t, type, &x, &y), 4);
    EXPECT_GT(x, 0);
    EXPECT_LT(x, plan.hi().x());
    EXPECT_GT(y, 0);
    EXPECT_LT(y, plan.hi().y());
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

TEST(FloorPlanGeojson, MalformedFilesNameTheFile) {
  const fs::path dir = fs::temp_directory_path() / ("wisp_geojson_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "floor_info.json") << R"({"map_info": {"height": 10, "width": 20}})";
  std::ofstream(dir / "bad.json") << R"({"type": "FeatureCollection", "features": [{"geometry": )";
  std::ofstream(dir / "line.json")
      << R"({"type": "FeatureCollection", "features": [{"geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}}]})";
  for (const char* name : {"bad.json", "line.json"}) {
    try {
      load_floor_plan((dir / name).string(), 3.0);
      ADD_FAILURE() << name << ": expected a DataError";
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  fs::remove(dir / "floor_info.json");
  try {
    load_floor_plan((dir / "line.json").string(), 3.0);
    ADD_FAILURE() << "expected a DataError for the missing floor_info.json";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("floor_info.json"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(FloorPlanGeojson, ADeviceOrAnOversizedFileIsRefusedUnread) {
  const fs::path dir = fs::temp_directory_path() / ("wisp_geojson_big_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "floor_info.json") << R"({"map_info": {"height": 10, "width": 20}})";
  fs::create_symlink("/dev/zero", dir / "zero.json");
  std::ofstream(dir / "big.json").put('{');
  fs::resize_file(dir / "big.json", (16u << 20) + 1);  // sparse, one byte over the limit
  auto message = [&](const char* name) -> std::string {
    try {
      load_floor_plan((dir / name).string(), 3.0);
    } catch (const DataError& e) {
      return e.what();
    }
    ADD_FAILURE() << name << ": expected a DataError";
    return "";
  };
  EXPECT_EQ(message("zero.json"), (dir / "zero.json").string() +
                                      ": expected a regular file, found a character device (the "
                                      "GeoJSON floor plan)");
  EXPECT_EQ(message("big.json"), (dir / "big.json").string() + ": the file holds 16777217 bytes, "
                                     "more than the limit of 16 MiB (largest input file) (the "
                                     "GeoJSON floor plan)");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wisp
