# An out-of-tree wisp plugin, built against the installed wisp package: the three lines a
# plugin author writes (plus the project line).
cmake_minimum_required(VERSION 3.16)
project(dead_reckoning_plugin LANGUAGES CXX)
find_package(wisp REQUIRED)
wisp_add_plugin(dead_reckoning SOURCES dead_reckoning.cpp)
# A sensor with a measurement type of its own (a PoseResidualModel).
wisp_add_plugin(wall_distance SOURCES wall_distance.cpp)
# A source and a sensor that agree on a sample type of their own (wheel_ticks.hpp).
wisp_add_plugin(wheel_ticks_source SOURCES wheel_ticks_source.cpp)
wisp_add_plugin(wheel_ticks_odometry SOURCES wheel_ticks_odometry.cpp)
