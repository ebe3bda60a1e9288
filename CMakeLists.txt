cmake_minimum_required(VERSION 3.16)
project(wisp VERSION 0.1.0 LANGUAGES CXX)

option(WISP_WITH_ROS "Build the ROS 1 bridge plugin (needs Debian's ROS packages)" OFF)
option(WISP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(WISP_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(WISP_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.70 REQUIRED COMPONENTS filesystem)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED)

# Where plugins land in the build tree and in an install; the loader searches both.
set(WISP_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins)
set(WISP_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/wisp/plugins)

include(wispPluginHelpers)

add_subdirectory(core)

# Every folder under plugins/ with a CMakeLists.txt is one plugin.
file(GLOB _wisp_plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/plugins/*)
list(SORT _wisp_plugin_dirs)
foreach(_dir ${_wisp_plugin_dirs})
  if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
# The `wisp` command's extensions are chosen at link time: plugins/ros_bridge adds its own
# (wisp eval --format bag, wisp stream) when built; otherwise they say how to build them.
if(NOT TARGET wisp_ros)
  target_sources(wisp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core/app/no_extensions.cpp)
endif()

if(WISP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WISP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(WISP_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# The CMake package: find_package(wisp) + wisp_add_plugin() for out-of-tree plugins.
include(CMakePackageConfigHelpers)
install(EXPORT wispTargets NAMESPACE wisp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wisp)
configure_package_config_file(cmake/wispConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wispConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wisp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wispConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wispConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/wispConfigVersion.cmake
              cmake/wispPluginHelpers.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wisp)
