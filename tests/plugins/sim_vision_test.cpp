// What a visual front end will see: ORB finds plenty of features on the textured corridor and
// almost none on the featureless stretch. Needs OpenCV's features2d in wisp_plugin_tests;
// skipped (with a note) when the suite is built without it.
#include <gtest/gtest.h>

#include "loader.hpp"
#include "sim_test_support.hpp"
#include "wisp/source.hpp"

#if __has_include(<opencv2/features2d.hpp>)
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#define WISP_SIM_HAVE_ORB 1
#endif

namespace wisp {
namespace {

using test::make_sim;
using test::kWorlds;

// ORB keypoints (up to 2000) on each frame of the first `seconds` of a path.
std::vector<size_t> orb_counts(const std::string& world, const std::string& waypoints,
                               double seconds) {
  std::vector<size_t> out;
#ifdef WISP_SIM_HAVE_ORB
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto sim = make_sim(loader, "world: {file: " + kWorlds + world + ", waypoints: " + waypoints +
                      "}\ncamera: {enabled: true, rate_hz: 2}\nrobot: {speed_mps: 0.6, "
                      "max_duration_s: " + std::to_string(seconds) + "}\n");
  auto orb = cv::ORB::create(2000);
  while (auto s = sim->next()) {
    const auto* f = s->as<RgbdFrame>();
    if (!f) continue;
    cv::Mat rgb(f->color.height, f->color.width, CV_8UC3,
                const_cast<uint8_t*>(f->color.data->data()));
    cv::Mat gray;
    cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
    std::vector<cv::KeyPoint> kp;
    orb->detect(gray, kp);
    out.push_back(kp.size());
  }
#else
  (void)world, (void)waypoints, (void)seconds;
#endif
  return out;
}

TEST(SimVision, OrbFindsAtLeast500FeaturesOnTexturedFrames) {
#ifndef WISP_SIM_HAVE_ORB
  GTEST_SKIP() << "built without OpenCV features2d (link OpenCV into wisp_plugin_tests)";
#endif
  // Along the south and north corridors, posters and doors on either side.
  for (const char* path : {"[[6, 5.2], [30, 5.2]]", "[[34, 15.8], [8, 15.8]]"}) {
    const auto counts = orb_counts("corridor.yaml", path, 20);
    ASSERT_FALSE(counts.empty());
    for (size_t i = 0; i < counts.size(); ++i)
      EXPECT_GE(counts[i], 500u) << path << " frame " << i;
  }
}

TEST(SimVision, OrbFindsFewerThan50FeaturesOnFeaturelessFrames) {
#ifndef WISP_SIM_HAVE_ORB
  GTEST_SKIP() << "built without OpenCV features2d (link OpenCV into wisp_plugin_tests)";
#endif
  // Up the featureless east leg, looking north along it.
  const auto counts = orb_counts("corridor_featureless.yaml", "[[36.8, 5.5], [36.8, 12]]", 6);
  ASSERT_FALSE(counts.empty());
  for (size_t i = 0; i < counts.size(); ++i) EXPECT_LT(counts[i], 50u) << "frame " << i;
}

}  // namespace
}  // namespace wisp
