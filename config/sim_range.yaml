# A 2-D range-only SLAM run on the built-in simulator: a robot drives two laps of a
# 20 m x 10 m loop with noisy wheel odometry and ranges to six beacons whose positions it does
# not know; the graph backend estimates the trajectory and the beacons together.
#
#   ./build/wisp run config/sim_range.yaml
#   ./build/wisp run config/sim_range.yaml --set run.seed=7 --set estimator.mode=sliding_window
#   ./build/wisp config explain sim      # every key of a plugin, with unit and default
description: 2-D range-only SLAM on the simulator (odometry + beacon ranges, graph backend)

run:
  name: sim_range
  seed: 1

sources:
  - type: sim
    world:
      waypoints: [[0, 0], [20, 0], [20, 10], [0, 10]]
    robot: {speed_mps: 0.5, turn_rate_rps: 0.5, laps: 2}
    odometry: {rate_hz: 50, noise_trans: 0.02, noise_rot: 0.02, noise_rot_per_m: 0.005}
    beacons: {count: 6, margin_m: 3}
    range: {rate_hz: 2, sigma_m: 0.1, max_range_m: 30}

sensors:
  - type: odometry
    inputs: [odom]
    # The same noise model the simulator draws from: the covariance is honest.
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
