# ORB RGB-D visual SLAM on 600 frames of a Microsoft 7-Scenes sequence (Kinect v1, 640x480,
# 30 Hz), with nothing to download:
#
#   ./build/wisp run config/vision_7scenes.yaml
#   ./build/wisp run config/vision_7scenes.yaml --set sources.0.last=99     # first 100 frames
#   ./build/wisp run config/vision_7scenes.yaml --set sources.0.path=DIR   # another sequence
#
# vision_orb emits a relative pose from each frame to the next; the graph keeps a node per
# frame (the keyframe thresholds are 0), so trajectory.tum has every tracked frame.
description: vision_orb on 7-Scenes frames 0-599 (RGB-D, ground truth from pose.txt)

run:
  name: vision_7scenes
  seed: 1

sources:
  - type: rgbd_7scenes
    path: ../../shared/data/rgbd/7scenes
    first: 0
    last: 599
    rate_hz: 30
    depth_scale: 1000

sensors:
  - type: vision_orb
    inputs: [rgbd]

estimator:
  type: graph
  pose: se3
  solve_every: 0          # a chain of relative poses: composing them is the optimum
  keyframe: {min_translation_m: 0, min_rotation_rad: 0, max_interval_s: 0}

evaluation: {align: se3}
