# Particle filter vs graph vs EKF on identical input (config/pf_sim_corridor.yaml: odometry
# and every scan's RSSI, the true AP map): the pf from a uniform start over the floor, the
# graph and the EKF with the map fixing their frame (a loose prior on the first pose). The pf
# is also run without the floor plan's radio walls, on the very model the other two use.
# (Paths in `set` resolve against the working folder, as --set does: run from the project root.)
#
#   ./build/wisp simulate config/pf_sim_corridor.yaml --output out/pf_sim_corridor_data
#   ./build/wisp compare config/compare_pf_sim_corridor.yaml --output out/cmp_pf
description: pf vs graph vs EKF, odometry + RSSI on a known AP map, simulated corridor
base: pf_sim_corridor.yaml
seeds: [1]
variants:
  - name: pf
    set: []
  - name: pf_no_radio_walls
    set: ["estimator.radio.walls=false"]
  - name: graph
    set: ["estimator={type: graph, pose: se2, map: {file: out/pf_sim_corridor_data/aps.csv}, ap_height_m: 2.0, prior: {sigma_xy_m: 1000, sigma_theta_rad: 10}, loss: {rssi: {kind: cauchy, scale: 3}}}"]
  - name: ekf
    set: ["estimator={type: ekf, map: {file: out/pf_sim_corridor_data/aps.csv}, ap_height_m: 2.0, initial: {sigma_xy_m: 1000, sigma_theta_rad: 10}, path_loss: {p0_dbm: -40, eta: 2.3}}"]
