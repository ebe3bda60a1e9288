# WiFi SLAM on real smartphone walks (ILC 2.0, site 2, floor F4) with odometry emulated from
# the ground truth plus noise (the walks carry none): the estimator gets the odometry and the
# raw RSSI of every scan and estimates the walker's path and the APs together (range-only
# SLAM, no survey). The walks are laid end to end; between two walks one odometry increment
# bridges the gap (the true displacement, with the same noise).
#
# wifi_rssi only forwards the readings (emit_rssi): it maps from the estimator's own poses and
# its fixes carry no information (tracking.information_scale 0), so what the estimator knows
# comes from the odometry and the RSSI alone. The AP-map error is against a reference map
# (config/maps/ilc_site2_F4_reference_aps.csv, mapped from all 26 walks' ground truth; ILC
# publishes no AP positions), after the trajectory's SE(3) alignment.
#
#   ./build/wisp run config/wifi_ilc_odometry.yaml
#   ./build/wisp run config/wifi_ilc_odometry.yaml --set 'estimator={type: ekf}'
#   ./build/wisp compare config/compare_graph_vs_ekf_ilc.yaml
description: WiFi RSSI + emulated odometry SLAM on ILC floor F4 (no survey), graph backend

run:
  name: wifi_ilc_odometry
  seed: 1

sources:
  - type: ilc
    path: ../../shared/data/wifi/ilc-site2-F4/path_data_files
    map_walks: [0, 1, 2, 3, 4, 5]
    reference_map: maps/ilc_site2_F4_reference_aps.csv
    # Phone step-counting / visual odometry quality: 5 % of distance, 0.05 rad per rad turned.
    odometry: {enabled: true, rate_hz: 2, noise_trans: 0.05, noise_rot: 0.05, noise_rot_per_m: 0.02}

sensors:
  - type: odometry
    inputs: [odom]
    # The emulation's own noise model: the covariance is honest.
    noise_trans: 0.05
    noise_rot: 0.05
    noise_rot_per_m: 0.02
  - type: wifi_rssi
    inputs: [wifi]
    pose_source: estimator
    emit_rssi: true
    rssi_threshold_dbm: -80
    min_observations: 3
    model: {sigma_db: 6, min_distance_m: 3}
    tracking: {information_scale: 0}
    fingerprint: {enabled: false}

# The global path-loss model (median of the reference map's fits: P(d0) -46.7 dBm, η 2.19).
estimator:
  type: graph
  pose: se2
  path_loss: {p0_dbm: -46.7, eta: 2.2, min_distance_m: 3}

evaluation: {align: se3, groundtruth_streams: [survey_pose], max_time_diff_s: 0.01}
