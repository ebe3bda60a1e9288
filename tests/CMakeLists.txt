# Test suites: unit/ (core pieces), plugins/ (loader and plugin behaviour, with fixture
# plugins built here), e2e/ (the `wisp` command end to end).
find_package(GTest REQUIRED)
include(GoogleTest)

set(WISP_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins)
get_filename_component(WISP_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)

function(wisp_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE wisp_core GTest::gtest_main GTest::gmock
                                        nlohmann_json::nlohmann_json yaml-cpp ${ARG_LIBRARIES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/core/src
                                             ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    WISP_EXE="$<TARGET_FILE:wisp>"
    WISP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WISP_BINARY_DIR="${CMAKE_BINARY_DIR}"
    WISP_DATA_DIR="${WISP_DATA_DIR}"
    WISP_TEST_PLUGIN_DIR="${WISP_TEST_PLUGIN_DIR}"
    WISP_BUILD_PLUGIN_DIR="${WISP_BUILD_PLUGIN_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600)
endfunction()

# Fixture plugins: one shared library per file in plugins/fixtures/, for loader tests
# (wrong API version, wrong kind, missing symbol, a codec for the decode path, ...).
file(GLOB _fixtures CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plugins/fixtures/*.cpp)
set(_fixture_targets)
foreach(_src ${_fixtures})
  get_filename_component(_name ${_src} NAME_WE)
  add_library(wisp_plugin_${_name} MODULE ${_src})
  target_link_libraries(wisp_plugin_${_name} PRIVATE wisp_core)
  set_target_properties(wisp_plugin_${_name} PROPERTIES PREFIX "" OUTPUT_NAME wisp_plugin_${_name}
                        LIBRARY_OUTPUT_DIRECTORY ${WISP_TEST_PLUGIN_DIR})
  list(APPEND _fixture_targets wisp_plugin_${_name})
endforeach()
# Hostile fixtures (a null descriptor, null fields, ...) in a folder of their own, so only the
# tests that pass --plugin-path .../hostile meet them.
file(GLOB _hostile CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plugins/fixtures/hostile/*.cpp)
foreach(_src ${_hostile})
  get_filename_component(_name ${_src} NAME_WE)
  add_library(wisp_hostile_plugin_${_name} MODULE ${_src})
  target_link_libraries(wisp_hostile_plugin_${_name} PRIVATE wisp_core)
  set_target_properties(wisp_hostile_plugin_${_name} PROPERTIES PREFIX ""
                        OUTPUT_NAME wisp_plugin_${_name}
                        LIBRARY_OUTPUT_DIRECTORY ${WISP_TEST_PLUGIN_DIR}/hostile)
  list(APPEND _fixture_targets wisp_hostile_plugin_${_name})
endforeach()

file(GLOB _unit CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
if(_unit)
  wisp_add_test_suite(wisp_unit_tests SOURCES ${_unit})
endif()

file(GLOB _plugin_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plugins/*.cpp)
if(_plugin_tests)
  # Plugin tests may use OpenCV to check what plugins produce (e.g. ORB features on simulated
  # frames); plugins themselves are reached only through the loader.
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d)
  wisp_add_test_suite(wisp_plugin_tests SOURCES ${_plugin_tests} LIBRARIES ${OpenCV_LIBS})
  target_include_directories(wisp_plugin_tests PRIVATE ${OpenCV_INCLUDE_DIRS})
  if(_fixture_targets)
    add_dependencies(wisp_plugin_tests ${_fixture_targets})
  endif()
endif()

# vision_orb's loop-detection module, linked in (plugins/vision_orb builds it as a static
# library); it drives the sim plugin through the loader for its frames.
if(TARGET wisp_vision_orb_loop)
  wisp_add_test_suite(wisp_vision_loop_tests SOURCES vision_loop/vision_loop_test.cpp
                      vision_loop/depth_icp_test.cpp vision_loop/guess_error_test.cpp
                      vision_loop/wifi_fingerprint_test.cpp vision_loop/loop_gate_test.cpp
                      LIBRARIES wisp_vision_orb_loop)
  if(TARGET wisp_plugin_sim)
    add_dependencies(wisp_vision_loop_tests wisp_plugin_sim)
  endif()
endif()

# wifi_rssi's radio map (GP over path-loss residuals, grid locator), linked in.
if(TARGET wisp_wifi_radio)
  wisp_add_test_suite(wisp_wifi_radio_tests SOURCES wifi_radio/gp_radio_map_test.cpp
                      wifi_radio/ap_mapper_reanchor_test.cpp
                      wifi_radio/online_fix_calibration_test.cpp
                      wifi_radio/wall_loss_estimate_test.cpp
                      LIBRARIES wisp_wifi_radio)
endif()

file(GLOB _e2e CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.cpp)
if(_e2e)
  find_package(ZLIB REQUIRED)  # the hostile-image test writes a PNG header's CRC
  wisp_add_test_suite(wisp_e2e_tests SOURCES ${_e2e} LIBRARIES ZLIB::ZLIB)
  add_dependencies(wisp_e2e_tests wisp ${_fixture_targets})
  # The PDR test reads bench_pdr_ilc's table (bench/ is added after tests/).
  if(WISP_BUILD_BENCH)
    add_dependencies(wisp_e2e_tests bench_pdr_ilc)
  endif()
endif()

# The ROS bridge's suites, only when it is built (WISP_WITH_ROS=ON).
if(TARGET wisp_ros)
  add_subdirectory(ros)
endif()

# A plugin built out of tree against the installed package, loaded by YAML.
add_test(NAME OutOfTreePlugin
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree/run_test.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(OutOfTreePlugin PROPERTIES TIMEOUT 600)

# `wisp eval` against bench/evo_reference.py, evo's algorithms written again in numpy, on the
# real trajectories (skipped, code 77, without numpy or the data).
# The first python3 that has numpy: the one on PATH, else the system's.
set(_numpy_python3 "")
find_program(WISP_PATH_PYTHON3 NAMES python3)
foreach(_py ${WISP_PATH_PYTHON3} /usr/bin/python3)
  if(NOT _numpy_python3 AND EXISTS ${_py})
    execute_process(COMMAND ${_py} -c "import numpy" RESULT_VARIABLE _no_numpy
                    OUTPUT_QUIET ERROR_QUIET)
    if(_no_numpy EQUAL 0)
      set(_numpy_python3 ${_py})
    endif()
  endif()
endforeach()
if(NOT _numpy_python3)
  set(_numpy_python3 ${WISP_PATH_PYTHON3})  # the test then reports the skip
endif()
if(_numpy_python3)
  add_test(NAME EvalEvoReference
           COMMAND ${_numpy_python3} ${PROJECT_SOURCE_DIR}/bench/evo_reference.py
                   --data ${WISP_DATA_DIR}/traj --wisp $<TARGET_FILE:wisp>)
  set_tests_properties(EvalEvoReference PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
