# UJIIndoorLoc (3 buildings, 520 APs): the training fingerprints are the radio map (map role),
# the 1,111 validation fingerprints are located by NN / WKNN in signal space (and by the
# path-loss tracker against the APs mapped from the training rows). Building and floor hit
# rates and the error within the right building and floor are scored by
# bench/wifi_tables.py (table 4) from the per-scan estimates file.
#
#   ./build/wisp run config/wifi_uji.yaml --set sensors.0.estimates_file=../out/uji.csv
description: UJIIndoorLoc WKNN fingerprinting, training = radio map, validation = test

run:
  name: wifi_uji
  seed: 1

sources:
  - type: ujiindoorloc
    file: ../../shared/data/wifi/ujiindoorloc/trainingData.csv
    test_file: ../../shared/data/wifi/ujiindoorloc/validationData.csv
    role: map
    origin: [-7700, 4864700]

sensors:
  - type: wifi_rssi
    inputs: [wifi, survey_pose, groundtruth]
    rssi_threshold_dbm: -200     # fingerprinting: every reading counts
    survey_max_dt_s: 0.01
    score_max_dt_s: 0.01
    fingerprint: {k: 3, strongest: 10, weights: inverse_distance}

estimator:
  type: graph
  pose: se2

evaluation: {align: none, max_time_diff_s: 0.01}
