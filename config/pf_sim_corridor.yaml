# The particle filter (plugins/pf) on the simulated office corridor: wheel odometry and the
# raw RSSI of every scan, the APs' true positions and path loss known (a map), the floor plan's
# walls as an accessibility map, and no known start: the particles begin uniform over the
# floor (global localisation). Scored at the scans, in the world's frame, no alignment.
#
# The map is the simulator's own AP list, written by `wisp simulate` of this same config:
#   ./build/wisp simulate config/pf_sim_corridor.yaml --output out/pf_sim_corridor_data
#   ./build/wisp run config/pf_sim_corridor.yaml
#   ./build/wisp compare config/compare_pf_sim_corridor.yaml   # pf vs graph vs EKF, same input
description: particle filter, odometry + WiFi RSSI on a known AP map, global start, corridor

run:
  name: pf_sim_corridor
  seed: 1

sources:
  - type: sim
    world:
      file: worlds/corridor.yaml
      waypoints: [[5.2, 5.2], [36.8, 5.2], [36.8, 15.8], [5.2, 15.8]]
    robot: {speed_mps: 0.6, turn_rate_rps: 0.5, laps: 2}
    odometry: {rate_hz: 50, noise_trans: 0.02, noise_rot: 0.02, noise_rot_per_m: 0.005,
               scale_bias: 0.003, yaw_bias_per_m: 0.0005}
    wifi: {enabled: true, rate_hz: 1, latency_s: 0.3, scan_drop: 0.02, reading_drop: 0.05,
           noise_sigma_db: 2, shadowing_sigma_db: 4, correlation_m: 3, wall_loss_db: 3}
    camera: {enabled: false}

sensors:
  - type: odometry
    inputs: [odom]
    noise_trans: 0.02
    noise_rot: 0.02
    noise_rot_per_m: 0.005
  # Only forwards each scan's readings (>= -70 dBm) as Rssi: the estimator holds the map.
  - type: wifi_rssi
    inputs: [wifi]
    emit_rssi: true
    rssi_every_scan: true
    rssi_threshold_dbm: -70
    model: {sigma_db: 4.5, ap_height_m: 2.0}
    tracking: {information_scale: 0}
    fingerprint: {enabled: false}

estimator:
  type: pf
  particles: 4000
  init: uniform
  floor_plan: {file: worlds/corridor.yaml}
  map: {file: ../out/pf_sim_corridor_data/aps.csv}
  ap_height_m: 2.0

evaluation: {align: none}
