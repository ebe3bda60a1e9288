wisp_add_plugin(odometry SOURCES odometry_sensor.cpp)
