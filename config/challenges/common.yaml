# What every challenge run shares: the simulated robot with only a camera and a WiFi scanner
# in use (the paper's setting: no wheel odometry in the main table), vision_orb and wifi_rssi
# as front ends, the graph backend, and the paper's degeneracy-driven switch. Each
# challenge_<scenario>.yaml includes this and adds its source (the simulated world); compare_challenge_*.yaml runs
# the variants (vision only, paper fusion, tight fusion, EKF) side by side.
run:
  seed: 1

sensors:
  - type: vision_orb
    inputs: [rgbd, groundtruth, wifi]   # ground truth only scores the loops (loop.truth_stream)
    camera: {optical_forward: true, body_from_camera: [0, 0, 1.0, 0, 0, 0]}
    # A lost frame's motion is the constant-velocity guess with the spread of a robot that
    # may speed up or turn by ~0.5 m/s² / 0.3 rad/s² over a frame: a smoothness prior, not
    # a measurement.
    covariance: {lost_sigma_m: 0.03, lost_sigma_rad: 0.02}
    # The simulator's depth is ~15x less noisy than a Kinect's: weighing it as such keeps
    # local BA from trading heading for sideways translation when facing a wall in a turn
    # (bf 40: 0.6-0.8 deg too much a corner, 2-lap ATE 0.84 m; bf 150: < 0.74 deg, 0.18 m).
    depth: {bf: 150}
    # Loops are gated by the WiFi fixes vision observes and by the fingerprints of the scans
    # nearest its keyframes (loop.wifi_stream).
    loop: {enabled: true, truth_stream: groundtruth, wifi_stream: wifi}
    # A frame ORB loses (no texture, no light) is carried by ICP on the depth images: the
    # walls' shape gives the turns and the sideways motion, the corridor's axis is left to
    # the constant-velocity guess (and WiFi). The "vision" variants of compare_challenge_*
    # turn it off to show ORB alone, as the paper's ORB-SLAM3.
    icp: {enabled: true}
  - type: wifi_rssi
    inputs: [wifi, groundtruth]  # ground truth only scores the fixes (tracking.*_m metrics)
    pose_source: estimator      # the AP map is built from the fused poses, online
    rssi_threshold_dbm: -75
    min_observations: 5
    mapping: {position_prior_sigma_m: 10}
    # Single-scan fixes are ~3x less accurate than their JᵀJ says on this world (bench/
    # wifi_crb.py: 5.9 m RMSE with the true map against a 1.9 m Cramér–Rao bound, the wall
    # losses being outside the model), so their information is scaled by ~(1.9/5.9)² ≈ 0.1:
    # what one fix is worth, e.g. to gate a loop closure.
    tracking: {information_scale: 0.1}

estimator:
  type: graph
  pose: se2
  mode: batch

fusion:
  mode: degeneracy              # the paper: WiFi carries the pose while vision is degenerate
  primary: vision_orb
  fallback: [wifi_rssi]
  threshold: 1000
  # Consecutive fixes share the errors of one online AP map (built from these very poses):
  # to the estimator they are worth ~10x fewer independent fixes. Measured on seed 1, 2 laps:
  # featureless ATE 1.22 m without this scale, 0.46 m with it; dark 0.91 m vs 0.46 m.
  fix_information_scale: 0.1

evaluation:
  align: se3
  rpe_delta: 1.0
  rpe_unit: m
