# Range-only WiFi SLAM on a herolab robot log (one AP at (9, 0), five antennas as five
# pseudo-APs herolab:ant1..5): the estimator gets the robot's odometry (the logged ground
# truth's increments plus seeded noise) and the raw RSSI of every scan, and estimates the path
# and the AP together; the AP error is against (9, 0) after the trajectory's SE(3) alignment.
# wifi_rssi only forwards the readings (emit_rssi; its fixes carry no information).
#
#   ./build/wisp run config/wifi_herolab_odometry.yaml
#   ./build/wisp run config/wifi_herolab_odometry.yaml --set 'estimator={type: ekf}'
#   ./build/wisp compare config/compare_graph_vs_ekf_herolab.yaml
description: herolab single-AP range-only SLAM from odometry + RSSI (AP at (9, 0)), graph backend

run:
  name: wifi_herolab_odometry
  seed: 1

sources:
  - type: herolab
    file: ../../shared/data/wifi/herolab-robot/Dataset1.datalog
    role: test
    odom: {noise_trans: 0.02, noise_rot: 0.02, noise_rot_per_m: 0.005}

sensors:
  - type: odometry
    inputs: [odom]
    noise_trans: 0.02
    noise_rot: 0.02
    noise_rot_per_m: 0.005
  - type: wifi_rssi
    inputs: [wifi]
    pose_source: estimator
    emit_rssi: true
    rssi_threshold_dbm: -200   # none: one AP, every reading counts
    min_observations: 3
    tracking: {information_scale: 0}
    fingerprint: {enabled: false}
    truth_ap: [9, 0]

estimator:
  type: graph
  pose: se2
  # The survey fit of config/wifi_herolab.yaml on Dataset1 (mean over the antennas: P(d0) -35.8
  # dBm, η 2.56), held fixed so both backends use one model.
  path_loss: {p0_dbm: -35.8, eta: 2.56}

evaluation: {align: se3}
