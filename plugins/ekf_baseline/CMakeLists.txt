wisp_add_plugin(ekf SOURCES ekf_estimator.cpp ekf_options.cpp ekf_filter.cpp rssi_prefilter.cpp)
