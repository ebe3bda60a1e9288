# Graph optimisation vs the EKF baseline on real smartphone walks (ILC 2.0 site 2 F4, walks
# 0-5 end to end), odometry emulated from the ground truth plus seeded noise (each seed draws
# another odometry), RSSI of every scan: range-only WiFi SLAM, no survey. Same samples for
# both backends; only the estimator section differs (same path-loss model, same landmark
# initialisation defaults). Tracking error = ATE after SE(3) alignment; AP-map error against
# the survey reference map (config/maps/ilc_site2_F4_reference_aps.csv), after the same
# alignment. The graph's trajectory is smoothed (batch), the EKF's filtered.
#
#   ./build/wisp compare config/compare_graph_vs_ekf_ilc.yaml --output out/cmp_ilc
description: graph vs EKF on ILC F4 (emulated odometry + RSSI), 3 seeds
base: wifi_ilc_odometry.yaml
seeds: [1, 2, 3]
variants:
  - name: graph
    set: []
  - name: ekf
    set: ["estimator={type: ekf, path_loss: {p0_dbm: -46.7, eta: 2.2, min_distance_m: 3}}"]
  # Odometry alone (no RSSI to the estimator): what WiFi adds, or costs.
  - name: odometry_only
    set: ["sensors.1.emit_rssi=false"]
