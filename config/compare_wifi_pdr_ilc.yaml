# WiFi only vs PDR + WiFi, graph vs EKF vs particle filter, on the held-out walks of ILC site1 F2
# (config/wifi_pdr_ilc.yaml): identical samples for every variant; in the WiFi-only rows the
# pdr sensor is given no IMU stream, so it emits nothing.
# Scored at the held-out scans in the floor's frame, no alignment; WKNN on the same scans is
# sensors.wifi_rssi.baselines.wknn_* of each run.
#
#   ./build/wisp compare config/compare_wifi_pdr_ilc.yaml --output out/cmp_pdr
description: WiFi only vs PDR + WiFi, graph vs EKF vs particle filter, ILC site1 F2 (every fifth walk held out)
base: wifi_pdr_ilc.yaml
seeds: [1]
variants:
  - name: graph_pdr_wifi
    set: []
  - name: graph_wifi
    set: ["sensors.0.inputs=[wifi]"]
  - name: ekf_pdr_wifi
    set: ["estimator={type: ekf, initial: {sigma_xy_m: 1000, sigma_theta_rad: 10}}"]
  # Without motion the EKF's walker moves by a random walk (1.5 m/sqrt(s), a walking pace),
  # and it is not gated: with its default gate, once off it rejects every later fix (the next
  # walk starts far from where the last ended) and never recovers.
  - name: ekf_wifi
    set: ["sensors.0.inputs=[wifi]",
          "estimator={type: ekf, initial: {sigma_xy_m: 1000, sigma_theta_rad: 10}, process_noise: {sigma_xy_m: 1.5}, gate_probability: 1}"]
  # The particle filter on the same input, restarting at each walk's first position fix
  # (pdr's gap between walks is a break).
  - name: pf_pdr_wifi
    set: ["estimator={type: pf, particles: 4000, init: first_fix}"]
  # ... and given the WKNN fixes alone (another input): the model fixes' JᵀJ covariance is
  # overconfident, which a filter that cannot revisit the past pays for most.
  - name: pf_pdr_wknn_fixes
    set: ["estimator={type: pf, particles: 4000, init: first_fix}", "sensors.1.tracking.fix=wknn"]
