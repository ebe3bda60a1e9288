wisp_add_plugin(wifi_rssi SOURCES wifi_rssi_sensor.cpp scan_filter.cpp ap_mapper.cpp tracker.cpp radio_map.cpp map_io.cpp
                fix_calibration.cpp)
