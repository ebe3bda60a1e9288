# Benchmarks (Google Benchmark). Each bench/<name>.cpp is one program, build/bench/bench_<name>;
# they load plugins by name through the loader, as a run does, and compare ratios measured in
# one run (ours vs a baseline on the same input) because the machines are shared and noisy.
find_package(benchmark REQUIRED)
get_filename_component(WISP_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(bench_${_name} ${_src})
  target_link_libraries(bench_${_name} PRIVATE wisp_core benchmark::benchmark
                                               nlohmann_json::nlohmann_json)
  target_include_directories(bench_${_name} PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
  target_compile_definitions(bench_${_name} PRIVATE
    WISP_DATA_DIR="${WISP_DATA_DIR}" WISP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WISP_BUILD_PLUGIN_DIR="${WISP_BUILD_PLUGIN_DIR}")
endforeach()

# The vision bench measures OpenCV contrib's RGB-D odometry as the peer, when it is there
# (libopencv-contrib-dev, which libopencv-dev brings on Debian).
if(TARGET bench_vision_7scenes)
  find_package(OpenCV QUIET COMPONENTS core imgcodecs imgproc rgbd)
  if(OpenCV_FOUND)
    target_link_libraries(bench_vision_7scenes PRIVATE ${OpenCV_LIBS})
    target_include_directories(bench_vision_7scenes PRIVATE ${OpenCV_INCLUDE_DIRS})
  endif()
endif()

# The allocation count covers the ROS bridge's encoder and message conversion when it is built.
if(TARGET wisp_ros)
  target_link_libraries(bench_alloc_per_frame PRIVATE wisp_ros)
  target_compile_definitions(bench_alloc_per_frame PRIVATE WISP_BENCH_ROS=1)
endif()
foreach(_p codec_png codec_rvl codec_zstd)
  if(TARGET wisp_plugin_${_p})
    add_dependencies(bench_alloc_per_frame wisp_plugin_${_p})
  endif()
endforeach()

# The ROS link bench needs the ROS bridge (WISP_WITH_ROS=ON).
if(TARGET wisp_ros)
  add_subdirectory(ros_link)
endif()
