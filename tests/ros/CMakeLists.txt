# ROS bridge tests, registered only when wisp is built with ROS (tests/CMakeLists.txt adds this
# folder when the wisp_ros target exists). The live tests start their own rosmaster on
# loopback, on a free port, with a private ROS_HOME.
file(GLOB _ros_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
wisp_add_test_suite(wisp_ros_tests SOURCES ${_ros_tests} LIBRARIES wisp_ros)
target_include_directories(wisp_ros_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e)
add_dependencies(wisp_ros_tests wisp wisp_plugin_rosbag wisp_plugin_ros_bridge wisp_plugin_depth_check
                 wisp_plugin_ros_publisher wisp_plugin_codec_rvl wisp_plugin_codec_png
                 wisp_plugin_sim wisp_plugin_vision_orb)
