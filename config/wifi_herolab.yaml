# WiFi mapping of the single access point of the herolab office (true position (9, 0)) from
# a robot's ground-truth poses and the raw RSSI of its five antennas (five pseudo-APs,
# herolab:ant1..5): each antenna's AP estimate, fitted P(d0), η and residual σ, and its
# error against (9, 0), are in metrics.json under sensors.wifi_rssi.ap.*.
#
#   ./build/wisp run config/wifi_herolab.yaml
#   ./build/wisp run config/wifi_herolab.yaml --set sources.0.file=../../shared/data/wifi/herolab-robot/Dataset3.datalog
description: herolab single-AP mapping from ground-truth poses (AP at (9, 0))

run:
  name: wifi_herolab
  seed: 1

sources:
  - type: herolab
    file: ../../shared/data/wifi/herolab-robot/Dataset1.datalog
    role: map

sensors:
  - type: wifi_rssi
    inputs: [wifi, survey_pose]
    rssi_threshold_dbm: -200   # none: one AP, every reading counts
    truth_ap: [9, 0]
    # The robot never drives past x = 7.2 m, so the AP lies outside the hull of its poses and
    # its distance trades against η: η is held near 2 and the position left free.
    mapping: {position_prior_sigma_m: 1000, eta_prior_sigma: 0.1}
    model: {loss: cauchy}
  - type: odometry              # the trajectory the graph keeps (odometry from the logs)
    inputs: [odom]

estimator:
  type: graph
  pose: se2

evaluation: {align: se3}
