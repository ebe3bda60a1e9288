# The ROS 1 bridge: built only with -DWISP_WITH_ROS=ON, against Debian's ROS packages
# (./setup.sh --with-ros installs them). Four pieces:
#   ros_bridge    (source)  live topics: colour, depth (raw or compressedDepth RVL/PNG), WiFi
#   rosbag        (source)  a ROS 1 bag played straight into a run, no master needed
#   ros_publisher (sensor)  publishes the estimate: PoseStamped, Path, MarkerArray of APs, tf
#   wisp_ros      (static)  message conversion shared by the three, the master watchdog, the bag
#                           trajectory reader of `wisp eval --format bag` and `wisp stream`
if(NOT WISP_WITH_ROS)
  message(STATUS "ros_bridge: skipped (WISP_WITH_ROS=OFF; ./setup.sh --with-ros builds it)")
  return()
endif()

# Debian ships roscpp's pkg-config file; rosbag_storage's names pluginlib, whose Debian package
# has no .pc (and whose CMake config needs ament), so that one is found by hand.
find_package(PkgConfig REQUIRED)
pkg_check_modules(WISP_ROSCPP REQUIRED IMPORTED_TARGET roscpp)
find_library(WISP_ROSBAG_STORAGE_LIB rosbag_storage)
find_library(WISP_ROSLZ4_LIB roslz4)
find_library(WISP_CONSOLE_BRIDGE_LIB console_bridge)
find_path(WISP_ROS_MSGS_INCLUDE sensor_msgs/CompressedImage.h)
find_library(WISP_CLASS_LOADER_LIB class_loader)
# rosbag/bag.h includes Debian's (ROS 2 layout) pluginlib, which reaches class_loader,
# rcpputils, rcutils and ament_index_cpp, each under its own include folder.
set(_wisp_ros_extra_includes)
foreach(_pkg pluginlib class_loader rcpputils rcutils ament_index_cpp)
  find_path(WISP_${_pkg}_INCLUDE NAMES ${_pkg} PATH_SUFFIXES ${_pkg} NO_DEFAULT_PATH
            PATHS /usr/include /usr/local/include)
  if(NOT WISP_${_pkg}_INCLUDE)
    message(FATAL_ERROR "ros_bridge: the ${_pkg} headers are missing; ./setup.sh --with-ros "
                        "installs them (or configure with -DWISP_WITH_ROS=OFF)")
  endif()
  list(APPEND _wisp_ros_extra_includes ${WISP_${_pkg}_INCLUDE})
endforeach()
foreach(_v WISP_ROSBAG_STORAGE_LIB WISP_ROSLZ4_LIB WISP_CONSOLE_BRIDGE_LIB WISP_CLASS_LOADER_LIB
           WISP_ROS_MSGS_INCLUDE)
  if(NOT ${_v})
    message(FATAL_ERROR "ros_bridge: ${_v} not found; install Debian's ROS packages with "
                        "./setup.sh --with-ros (or configure with -DWISP_WITH_ROS=OFF)")
  endif()
endforeach()
foreach(_h geometry_msgs/PoseStamped.h nav_msgs/Path.h visualization_msgs/MarkerArray.h
           tf2_msgs/TFMessage.h std_msgs/String.h rosbag/view.h)
  if(NOT EXISTS ${WISP_ROS_MSGS_INCLUDE}/${_h})
    message(FATAL_ERROR "ros_bridge: ${_h} not found under ${WISP_ROS_MSGS_INCLUDE}; "
                        "./setup.sh --with-ros installs the message packages")
  endif()
endforeach()
message(STATUS "ros_bridge: building against ROS 1 (roscpp ${WISP_ROSCPP_VERSION})")

add_library(wisp_ros_deps INTERFACE)
target_link_libraries(wisp_ros_deps INTERFACE PkgConfig::WISP_ROSCPP ${WISP_ROSBAG_STORAGE_LIB}
                                              ${WISP_ROSLZ4_LIB} ${WISP_CONSOLE_BRIDGE_LIB}
                                              ${WISP_CLASS_LOADER_LIB})
target_include_directories(wisp_ros_deps SYSTEM INTERFACE ${WISP_ROS_MSGS_INCLUDE}
                                                          ${_wisp_ros_extra_includes})

add_library(wisp_ros STATIC ros_messages.cpp ros_bridge_options.cpp bag_io.cpp ros_node.cpp master_watchdog.cpp
                            pair_encoder.cpp)
target_include_directories(wisp_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(wisp_ros PUBLIC wisp_core wisp_ros_deps)
target_compile_options(wisp_ros PRIVATE -Wall -Wextra)

wisp_add_plugin(ros_bridge SOURCES ros_bridge_source.cpp LIBRARIES wisp_ros)
wisp_add_plugin(rosbag SOURCES rosbag_source.cpp LIBRARIES wisp_ros)
wisp_add_plugin(ros_publisher SOURCES ros_publisher.cpp LIBRARIES wisp_ros)

# The `wisp` command's ROS extensions: `wisp eval --format bag`, `wisp stream`.
target_sources(wisp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app/ros_extensions.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/app/stream_command.cpp)
target_link_libraries(wisp PRIVATE wisp_ros)
target_include_directories(wisp PRIVATE ${PROJECT_SOURCE_DIR}/core/app)
