# Graph optimisation vs the EKF baseline on the herolab robot log Dataset1 (one AP at (9, 0),
# five antennas as five pseudo-APs): odometry from the logged ground truth plus seeded noise,
# raw RSSI of every scan, range-only WiFi SLAM. The AP-map error ("landmark RMSE") is each
# antenna's AP estimate against (9, 0) after the trajectory's SE(3) alignment.
#
#   ./build/wisp compare config/compare_graph_vs_ekf_herolab.yaml --output out/cmp_herolab
description: graph vs EKF on herolab Dataset1 (odometry + RSSI, AP at (9, 0)), 3 seeds
base: wifi_herolab_odometry.yaml
seeds: [1, 2, 3]
variants:
  - name: graph
    set: []
  - name: ekf
    set: ["estimator={type: ekf, path_loss: {p0_dbm: -35.8, eta: 2.56}}"]
