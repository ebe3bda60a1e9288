# Survey-free WiFi SLAM on real walks (Lim 2009's setting): ILC site1 F2, the walks one after
# another in file-name order (ILC's ids begin with their creation time), no radio map and no
# ground truth given to anything but the scoring. The particle filter moves by the phone's PDR,
# starts each walk uniformly over the floor's walkable area (ILC's geojson_map.json: the outline
# less the shops) with the compass heading, learns
# every AP per particle from its own path and carries the maps from walk to walk.
# Experimental: it does not converge yet (plugins/pf/README.md, "Not yet").
#
#   ./build/wisp run config/survey_free_ilc.yaml
#   ./build/wisp run config/survey_free_ilc.yaml --set sources.0.path=DIR   # another floor
description: survey-free WiFi SLAM with PDR on ILC site1 F2, walks in order (experimental)

run:
  name: survey_free_ilc
  seed: 1

sources:
  - type: ilc
    path: ../../shared/data/wifi/ilc-site1-F2/path_data_files
    # Every walk is scored (its truth goes to groundtruth only); none is a survey.
    test_every: 1

sensors:
  - type: pdr
    inputs: [imu, wifi]
    cut_streams: [wifi]
    # The compass yaw once a walk (its per-walk error measured in plugins/pdr/README.md): the
    # uniform start draws its headings from it.
    absolute_heading: {sigma_rad: 0.15}
  # Forwards each scan's readings (>= -75 dBm) as Rssi; nothing is mapped here.
  - type: wifi_rssi
    inputs: [wifi]
    emit_rssi: true
    rssi_every_scan: true
    rssi_threshold_dbm: -75
    model: {sigma_db: 6, min_distance_m: 3}
    tracking: {information_scale: 0}
    fingerprint: {enabled: false}

estimator:
  type: pf
  particles: 4000
  init: uniform
  # The plan beside the walks, so that another floor (--set sources.0.path=) brings its own.
  floor_plan:
    file: ${sources.0.path}/../geojson_map.json
  radio: {walls: false}
  slam: {enabled: true, p0_prior_dbm: -45, p0_prior_sigma_db: 8}
  path_loss: {eta: 2.2, min_distance_m: 3}

evaluation: {align: none, max_time_diff_s: 0.01}
