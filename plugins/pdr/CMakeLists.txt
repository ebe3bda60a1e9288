wisp_add_plugin(pdr SOURCES pdr_sensor.cpp pdr_options.cpp step_detector.cpp heading_filter.cpp
                motion_increment.cpp)
