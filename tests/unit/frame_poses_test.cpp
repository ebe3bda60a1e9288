// ros_publisher's per-frame pose: with the graph, whose nodes are keyframes only, every frame
// still gets its pose when its sample is processed (the last pose composed with the tracker's
// motion for the frame), equal to the truth on exact odometry, and at a keyframe the node.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../../plugins/ros_bridge/frame_poses.hpp"
#include "graph/graph_estimator.hpp"
#include "wisp/config.hpp"

namespace wisp::ros1 {
namespace {

TEST(FramePoses, EveryTrackedFrameGetsItsPoseNotOnlyTheKeyframes) {
  auto root = std::make_shared<ConfigNode>(parse_config_string(
      "pose: se3\nkeyframe:\n  min_translation_m: 0.5\n  min_rotation_rad: 10\n"
      "  max_interval_s: 100\n",
      "test.yaml"));
  GraphEstimator::schema().validate(*root, "estimator");
  GraphEstimator graph(Config(root, root.get(), "estimator", 1));
  FramePoses poses;
  int frames = 0, published = 0, keyframe_poses = 0;
  double last_latest = -1, worst = 0;
  for (int k = 0; k < 90; ++k) {  // 3 s at 30 fps on an arc, 0.05 m and 0.01 rad a frame
    RelativePose r;
    r.t_from = k / 30.0;
    r.t_to = (k + 1) / 30.0;
    r.delta = Pose3::from_pose2(Pose2(0.05, 0, 0.01));
    r.covariance = Matrix6d::Identity() * 1e-4;
    poses.observe("vision_orb", r);
    poses.observe("wifi", PoseFix{});  // other measurements are not motions
    graph.add(r);
    graph.update();
    ++frames;
    const auto latest = graph.latest_pose();
    if (latest && latest->t != last_latest) ++keyframe_poses, last_latest = latest->t;
    const auto p = poses.at(r.t_to, graph);
    if (!p) continue;
    ++published;
    EXPECT_EQ(p->t, r.t_to);
    // Exact odometry: the truth is k+1 steps of the same motion.
    Pose2 truth;
    for (int j = 0; j <= k; ++j) truth = truth.compose(Pose2(0.05, 0, 0.01));
    worst = std::max(worst, std::hypot(p->pose.t.x() - truth.x, p->pose.t.y() - truth.y));
    if (latest && latest->t == r.t_to) EXPECT_EQ(p->pose.t, latest->pose.t);
  }
  std::printf("%d frames: %d poses published, %d distinct latest_pose() times, worst %.2g m\n",
              frames, published, keyframe_poses, worst);
  EXPECT_EQ(published, frames);
  EXPECT_LT(keyframe_poses, frames / 5);  // what latest_pose() alone gave: keyframes
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace wisp::ros1
