# The default simulated world with nothing to download: a robot drives two laps (~5 minutes)
# of the corridor of an 882 m² office floor (config/worlds/corridor.yaml), with 50 Hz wheel
# odometry (noisy and slightly biased), 1 Hz WiFi scans of ~300 APs, a 15 Hz 640x480 RGB-D
# camera and eight UWB-style range beacons. This is the clean scenario; sim_dark,
# sim_occlusion, sim_featureless and sim_lookalike each add one hard part.
#
#   ./build/wisp run config/sim_corridor.yaml
#   ./build/wisp simulate config/sim_corridor.yaml --output out/sim_corridor_data
#
# This run uses odometry and the beacon ranges (fast: the default that runs anywhere); the
# `wifi` and `rgbd` streams are simulated and yielded but not consumed. The paper's system on
# the same world, camera + WiFi fused: config/challenge_corridor.yaml (and _dark, _occlusion,
# _featureless, _lookalike; bench/challenges.py tabulates them).
description: the simulated office corridor, clean (odometry + beacons; WiFi and RGB-D yielded)

run:
  name: sim_corridor
  seed: 1

sources:
  - type: sim
    world:
      file: worlds/corridor.yaml
      waypoints: [[5.2, 5.2], [36.8, 5.2], [36.8, 15.8], [5.2, 15.8]]
    robot: {speed_mps: 0.6, turn_rate_rps: 0.5, laps: 2}
    odometry: {rate_hz: 50, noise_trans: 0.02, noise_rot: 0.02, noise_rot_per_m: 0.005,
               scale_bias: 0.003, yaw_bias_per_m: 0.0005}
    beacons:
      positions: [[4.3, 4.3], [20, 4.3], [37.7, 4.3], [37.7, 10.5], [37.7, 16.7], [20, 16.7],
                  [4.3, 16.7], [4.3, 10.5]]
    range: {rate_hz: 2, sigma_m: 0.1, max_range_m: 30}
    wifi: {enabled: true, rate_hz: 1, latency_s: 0.3, scan_drop: 0.02, reading_drop: 0.05,
           noise_sigma_db: 2, shadowing_sigma_db: 4, correlation_m: 3, wall_loss_db: 3}
    camera: {enabled: true, rate_hz: 15, width: 640, height: 480}

sensors:
  - type: odometry
    inputs: [odom]
    noise_trans: 0.02
    noise_rot: 0.02
    noise_rot_per_m: 0.005
  - type: ranging
    inputs: [range]
    sigma_m: 0.1

estimator:
  type: graph
  pose: se2
  mode: batch

evaluation:
  align: se3
  rpe_delta: 1.0
  rpe_unit: m
