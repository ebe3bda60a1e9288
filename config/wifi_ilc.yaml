# WiFi SLAM on real smartphone walks (ILC 2.0, site 2, floor F4): the APs are mapped from the
# ground-truth poses of the mapping walks (Algorithm 1), then each scan of the held-out walks
# is located on the radio map alone: each AP's path-loss fit plus a Gaussian process over its
# readings' residuals (model.kind gp, plugins/wifi_rssi/README.md), a scan scored as one
# joint likelihood over the mapped area and held to the floor's walkable area, its covariance
# calibrated on the survey. The graph estimator turns each fix into a
# pose (no odometry), so ate_rmse_m is the tracking error, in the floor's frame (no
# alignment). The NN / WKNN fingerprint baselines on the same split are in
# sensors.wifi_rssi.baselines.* of metrics.json.
#
#   ./build/wisp run config/wifi_ilc.yaml
#   ./build/wisp run config/wifi_ilc.yaml --set sensors.0.rssi_threshold_dbm=-70
#   ./build/wisp run config/wifi_ilc.yaml --set sources.0.path=DIR  # another floor, same format
description: WiFi RSSI mapping + single-scan tracking on ILC floor F4 (fixed split)

run:
  name: wifi_ilc
  seed: 1

sources:
  - type: ilc
    path: ../../shared/data/wifi/ilc-site2-F4/path_data_files
    # Fixed split: every 5th walk (in file-name order) is held out, the other 21 map.
    test_walks: [0, 5, 10, 15, 20, 25]
    # Readings the phone last saw more than max_age_s (5 s, the default) before the scan are
    # dropped at the source.

sensors:
  - type: wifi_rssi
    inputs: [wifi, survey_pose, groundtruth]
    # β = -80 dBm, not the paper's -60: on these sparse phone scans -60 leaves 41 of the 97
    # held-out scans with fewer than three mapped APs (bench/wifi_tables, threshold table).
    rssi_threshold_dbm: -80
    min_observations: 3
    # phone held ~1.5 m below ceiling APs: model.min_distance_m 3
    mapping: {position_prior_sigma_m: 10}  # an AP heard along one corridor stays near it
    model: {kind: gp, min_distance_m: 3}
    # A fix stays on the floor's walkable area: the geojson plan beside the walks (its outline
    # less its shops), found from sources.0.path so that another floor brings its own.
    gp:
      walkable_area: ${sources.0.path}/../geojson_map.json
    tracking: {calibrate: true}

estimator:
  type: graph
  pose: se2

evaluation: {align: none, max_time_diff_s: 0.01}
