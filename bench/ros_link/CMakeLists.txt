# bench_ros_link: the remote-SLAM table over ROS on loopback (only with WISP_WITH_ROS).
add_executable(bench_ros_link ros_link.cpp)
target_link_libraries(bench_ros_link PRIVATE wisp_ros wisp_core)
target_include_directories(bench_ros_link PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_compile_definitions(bench_ros_link PRIVATE WISP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  WISP_DATA_DIR="${WISP_DATA_DIR}"
                                                  WISP_BUILD_PLUGIN_DIR="${WISP_BUILD_PLUGIN_DIR}")
add_dependencies(bench_ros_link wisp_plugin_sim wisp_plugin_codec_png wisp_plugin_codec_rvl)
