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
    # What one fix is worth, e.g. to gate a loop closure: where the map is built from good
    # poses the fixes are at their Cramér–Rao bound (bench/wifi_crb.py: 1.8-2.8 m), but where
    # the map comes from a stretch vision lost they are ~3x worse (featureless: 5.9 m), so
    # their JᵀJ is scaled by ~(1/3)² ≈ 0.1.
    tracking: {information_scale: 0.1}
  # Wheel odometry, off in the main table (the paper's setting: camera and WiFi only); the
  # "+odometry" variants of compare_challenge_* turn it on for the second table.
  - type: odometry
    enabled: false
    every_n: 5                  # 10 Hz of the source's 50 Hz: the motion in between composed

estimator:
  type: graph
  pose: se2
  mode: batch

fusion:
  mode: degeneracy              # the paper: WiFi carries the pose while vision is degenerate
  primary: vision_orb
  fallback: [wifi_rssi]
  threshold: 1000
  # Consecutive fixes share the errors of one online AP map (built from these very poses),
  # so a lost stretch of ~30 s gets about one independent fix's worth: 0.03 each. Measured,
  # featureless / dark ATE over seeds 1 and 2 (2 laps): 1.27 / 0.91 m (seed 1) at 1;
  # 0.55 / 0.37 at 0.1; 0.39 / 0.17 at 0.03; 0.36 / 0.13 (seed 1) at 0.01. Vision with its
  # depth fallback and no WiFi: 0.36 / 0.07. Fixes 2-6 m off cannot improve what ICP keeps
  # within 0.4 m; they are the backstop for longer stretches.
  fix_information_scale: 0.03

evaluation:
  align: se3
  rpe_delta: 1.0
  rpe_unit: m
