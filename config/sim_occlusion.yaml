# The corridor (sim_corridor.yaml) with people in front of the camera: a person-sized box
# walking back and forth 1.3 m ahead, covering a third of the view, at t = 40-70 s and
# 200-230 s, and someone filling the view from 0.3 m (too near for depth) at 15-30 s and
# 167-182 s, on the south leg of each lap. World: worlds/corridor_occlusion.yaml.
#
#   ./build/wisp run config/sim_occlusion.yaml
#   ./build/wisp simulate config/sim_occlusion.yaml --output out/sim_occlusion_data
description: the corridor with a person walking in front of the camera (odometry + beacons; WiFi and RGB-D yielded)

run:
  name: sim_occlusion
  seed: 1

sources:
  - type: sim
    world:
      file: worlds/corridor_occlusion.yaml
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
