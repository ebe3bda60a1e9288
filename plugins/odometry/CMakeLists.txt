wisp_add_plugin(odometry SOURCES odometry_sensor.cpp odometry_options.cpp)
