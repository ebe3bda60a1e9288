# Survey-free WiFi SLAM as Lim (2009) ran it, on the simulated office corridor: a walker at
# 1 m/s, four laps, no motion sensor (the particle filter's human model moves the particles),
# no AP map (every AP is learned by each particle from its own path), and no known start (the
# particles begin uniform over the floor's 882 m²). The walls are the accessibility map.
# Scored at the scans, in the world's frame, no alignment (plugins/pf/README.md, figures).
#
#   ./build/wisp run config/pf_sim_human.yaml
#   ./build/wisp run config/pf_sim_human.yaml --set run.seed=2   # another AP field and walk
description: particle filter, human model only, APs unknown, global start, corridor

run:
  name: pf_sim_human
  seed: 1

sources:
  - type: sim
    world:
      file: worlds/corridor.yaml
      waypoints: [[5.2, 5.2], [36.8, 5.2], [36.8, 15.8], [5.2, 15.8]]
    robot: {speed_mps: 1.0, turn_rate_rps: 0.5, laps: 4}
    odometry: {rate_hz: 50}
    wifi: {enabled: true, rate_hz: 1, latency_s: 0.3, scan_drop: 0.02, reading_drop: 0.05,
           noise_sigma_db: 2, shadowing_sigma_db: 4, correlation_m: 3, wall_loss_db: 3}
    camera: {enabled: false}

sensors:
  # Only forwards each scan's readings (>= -70 dBm) as Rssi; nothing is mapped here.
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
  motion: human
  floor_plan: {file: worlds/corridor.yaml}
  ap_height_m: 2.0
  # Each particle places its own readings of a new AP: the map grows while the cloud is
  # spread over the floor, which it is for the whole first lap.
  slam: {enabled: true, placement: particle}

evaluation: {align: none}
