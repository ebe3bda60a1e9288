# WiFi only vs PDR + WiFi, graph vs EKF, on the held-out walks of ILC site1 F2
# (config/wifi_pdr_ilc.yaml): identical samples for every variant; WiFi only reads no IMU.
# Scored at the held-out scans in the floor's frame, no alignment; WKNN on the same scans is
# sensors.wifi_rssi.baselines.wknn_* of each run.
#
#   ./build/wisp compare config/compare_wifi_pdr_ilc.yaml --output out/cmp_pdr
description: WiFi only vs PDR + WiFi, graph vs EKF, ILC site1 F2 (every fifth walk held out)
base: wifi_pdr_ilc.yaml
seeds: [1]
variants:
  - name: graph_pdr_wifi
    set: []
  - name: graph_wifi
    set: ["sources.0.imu=none"]
  - name: ekf_pdr_wifi
    set: ["estimator={type: ekf, initial: {sigma_xy_m: 1000, sigma_theta_rad: 10}}"]
  - name: ekf_wifi
    set: ["sources.0.imu=none",
          "estimator={type: ekf, initial: {sigma_xy_m: 1000, sigma_theta_rad: 10}}"]
