# Challenge: someone walks just ahead of the robot at 15-30 s and 167-182 s, filling the
# view from 0.3 m (no depth that near, nothing for ORB), and a person crosses in front of the
# camera at 40-70 s and 200-230 s.
# Camera and WiFi only (no wheel odometry); paper-mode fusion: WiFi carries the pose while
# vision is degenerate. Variants side by side: compare_challenge_occlusion.yaml; all scenarios:
# bench/challenges.py.
#
#   ./build/wisp run config/challenge_occlusion.yaml
include: challenges/common.yaml
description: "challenge: occlusion by a person, vision + WiFi fusion (paper mode)"
run: {name: challenge_occlusion}
sources:
  - type: sim
    world:
      file: worlds/corridor_occlusion.yaml
      waypoints: [[5.2, 5.2], [36.8, 5.2], [36.8, 15.8], [5.2, 15.8]]
    robot: {speed_mps: 0.6, turn_rate_rps: 0.5, laps: 2}
    odometry: {rate_hz: 50, noise_trans: 0.02, noise_rot: 0.02, noise_rot_per_m: 0.005,
               scale_bias: 0.003, yaw_bias_per_m: 0.0005}
    wifi: {enabled: true, rate_hz: 1, latency_s: 0.3, scan_drop: 0.02, reading_drop: 0.05,
           noise_sigma_db: 2, shadowing_sigma_db: 4, correlation_m: 3, wall_loss_db: 3}
    camera: {enabled: true, rate_hz: 15, width: 640, height: 480}

