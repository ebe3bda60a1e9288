wisp_add_plugin(wifi_rssi SOURCES wifi_rssi_sensor.cpp scan_filter.cpp ap_mapper.cpp wall_loss_estimate.cpp tracker.cpp radio_map.cpp map_io.cpp
                fix_calibration.cpp gp_radio_map.cpp gp_locator.cpp gp_options.cpp online_fix_calibration.cpp
                wifi_rssi_options.cpp)

# The radio map's pieces as a static library too, for tests/wifi_radio/ (the plugin itself is
# reached only through the loader).
add_library(wisp_wifi_radio STATIC ap_mapper.cpp gp_radio_map.cpp gp_locator.cpp scan_filter.cpp
            online_fix_calibration.cpp wall_loss_estimate.cpp)
target_link_libraries(wisp_wifi_radio PUBLIC wisp_core Ceres::ceres)
target_include_directories(wisp_wifi_radio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(wisp_wifi_radio PROPERTIES POSITION_INDEPENDENT_CODE ON)
