# Experiment 1 as the issue states it: the simulated corridor with wheel odometry + WiFi RSSI
# (no beacons, no camera), the APs mapped online as landmarks by each backend from the same
# raw readings: graph vs EKF, 3 seeds. (compare_graph_vs_ekf_sim.yaml is the range-only twin.)
#
#   ./build/wisp compare config/compare_graph_vs_ekf_sim_rssi.yaml
description: graph vs EKF on the simulated corridor, odometry + RSSI SLAM, 3 seeds
base: sim_corridor.yaml
seeds: [1, 2, 3]
set:
  - "sources.0.camera.enabled=false"
  - "sources.0.robot.laps=1"
  - "sensors.1={type: wifi_rssi, inputs: [wifi], pose_source: estimator, emit_rssi: true, rssi_threshold_dbm: -70, min_observations: 3, model: {sigma_db: 4.5, ap_height_m: 2.0}, tracking: {information_scale: 0}, fingerprint: {enabled: false}}"
variants:
  - name: graph
    set: ["estimator.path_loss={estimate: true, p0_dbm: -40, eta: 2.2}", "estimator.ap_height_m=2.0"]
  - name: ekf
    set: ["estimator={type: ekf, path_loss: {p0_dbm: -40, eta: 2.2}}"]
  - name: odometry_only
    set: ["sensors.1.emit_rssi=false"]
