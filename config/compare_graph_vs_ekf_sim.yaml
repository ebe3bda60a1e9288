# Graph optimisation vs the EKF baseline on the 2-D range-only simulation, five seeds: the
# same samples (same seed, same source instance) go to both backends; only the estimator
# section differs.
#
#   ./build/wisp compare config/compare_graph_vs_ekf_sim.yaml
description: graph vs EKF on sim_range (odometry + beacon ranges), 5 seeds
base: sim_range.yaml
seeds: [1, 2, 3, 4, 5]
variants:
  - name: graph
    set: []
  - name: ekf
    set: ["estimator={type: ekf}"]
