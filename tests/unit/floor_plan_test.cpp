// The floor plan behind the multi-wall radio model: which walls a line crosses, and the
// file format's errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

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
  fs::remove(p);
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
