# bench_ros_link: the remote-SLAM table over ROS on loopback (only with WISP_WITH_ROS).
add_executable(bench_ros_link ros_link.cpp)
target_link_libraries(bench_ros_link PRIVATE wisp_ros wisp_core)
target_include_directories(bench_ros_link PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_compile_definitions(bench_ros_link PRIVATE WISP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  WISP_DATA_DIR="${WISP_DATA_DIR}"
                                                  WISP_BUILD_PLUGIN_DIR="${WISP_BUILD_PLUGIN_DIR}")
add_dependencies(bench_ros_link wisp_plugin_sim wisp_plugin_codec_png wisp_plugin_codec_rvl)

# bench_ros_pose_latency: capture -> pose end to end through `wisp run` (ros_bridge, vision_orb,
# ros_publisher), each codec, with the stages the server stamps.
add_executable(bench_ros_pose_latency pose_latency.cpp)
target_link_libraries(bench_ros_pose_latency PRIVATE wisp_ros wisp_core nlohmann_json::nlohmann_json)
target_include_directories(bench_ros_pose_latency PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_compile_definitions(bench_ros_pose_latency PRIVATE WISP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                          WISP_DATA_DIR="${WISP_DATA_DIR}"
                                                          WISP_BUILD_PLUGIN_DIR="${WISP_BUILD_PLUGIN_DIR}"
                                                          WISP_EXE="$<TARGET_FILE:wisp>")
add_dependencies(bench_ros_pose_latency wisp wisp_plugin_sim wisp_plugin_codec_png wisp_plugin_codec_rvl
                 wisp_plugin_ros_bridge wisp_plugin_ros_publisher wisp_plugin_vision_orb)
