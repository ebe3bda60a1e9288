# WiFi tracking with the phone's own motion on real walks (ILC 2.0, site 1, floor F2, the
# dense floor): the APs are mapped from the survey poses of the mapping walks (Algorithm 1),
# then each held-out walk is tracked by its WiFi fixes (Algorithm 2) and its pedestrian dead
# reckoning (plugins/pdr: steps, stride and heading from the phone's IMU) together in the
# graph. Scored at the held-out scans in the floor's frame, no alignment; the NN / WKNN
# fingerprint baselines on the same scans are in sensors.wifi_rssi.baselines.*.
#
#   ./build/wisp run config/wifi_pdr_ilc.yaml
#   ./build/wisp run config/wifi_pdr_ilc.yaml --set 'estimator={type: ekf}'
#   ./build/wisp compare config/compare_wifi_pdr_ilc.yaml     # WiFi only vs PDR + WiFi, graph vs EKF
#   ./build/wisp run config/wifi_pdr_ilc.yaml --set sources.0.path=DIR  # another floor
description: WiFi fixes + PDR from the phone's IMU on ILC site1 F2 (every fifth walk held out)

run:
  name: wifi_pdr_ilc
  seed: 1

sources:
  - type: ilc
    path: ../../shared/data/wifi/ilc-site1-F2/path_data_files
    # Every fifth walk (in file-name order: 0, 5, 10, ...) is held out, on any floor; the
    # others map.
    test_every: 5
    # The mapping walks' motion is their survey; only the held-out walks need the IMU.
    imu: test

sensors:
  - type: pdr
    # First: at a scan its motion reaches the estimator before the fix.
    inputs: [imu, wifi]
    # A measurement ends at every scan, so the estimator has a pose there.
    cut_streams: [wifi]
    # The rotation vector's yaw is magnetic, in the floor's east-north frame: one loose
    # heading fix at the start of each walk (its per-walk error on F2: 8.7 deg std).
    absolute_heading: {sigma_rad: 0.15}

  - type: wifi_rssi
    inputs: [wifi, survey_pose, groundtruth]
    rssi_threshold_dbm: -80
    min_observations: 3
    model: {min_distance_m: 3}
    mapping: {position_prior_sigma_m: 10}
    # Two fixes a scan, each with its own covariance: the AP model's (LM, JᵀJ) and the
    # fingerprints' (WKNN, its neighbours' spread). Where walks are dense the fingerprints
    # are better, where they are sparse (site2 F4) the model is; the estimator weighs them.
    # How far to trust them is measured on the survey (two-fold cross-validation over the
    # mapping walks) and their covariances inflated by it (sensors.wifi_rssi.tracking.*).
    tracking: {fix: both, calibrate: true}

estimator:
  type: graph
  pose: se2
  # No known start: the first node is placed by the fixes, not held at the origin.
  prior: {sigma_xy_m: 1000, sigma_theta_rad: 10}
  loss:
    pose_fix: {kind: cauchy, scale: 2}

evaluation: {align: none, max_time_diff_s: 0.01}
