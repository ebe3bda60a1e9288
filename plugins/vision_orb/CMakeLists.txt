find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d calib3d imgcodecs)
wisp_add_plugin(vision_orb SOURCES vision_orb_sensor.cpp orb_extractor.cpp frame.cpp map.cpp
                matcher.cpp pose_optimizer.cpp pnp.cpp local_ba.cpp tracker.cpp self_test.cpp
                depth_icp.cpp depth_fallback.cpp guess_error.cpp lost_stretch_score.cpp
                wifi_fingerprint.cpp loop_gate.cpp vision_orb_options.cpp
                LIBRARIES ${OpenCV_LIBS})
target_include_directories(wisp_plugin_vision_orb PRIVATE ${OpenCV_INCLUDE_DIRS})

# Loop detection: the ORB vocabulary (vocabulary.cpp, shipped in vocabulary/) and the keyframe
# database with geometric verification (loop_detector.cpp). The same sources also build a
# static library for the vocabulary trainer and the tests (tests/vision_loop/).
target_sources(wisp_plugin_vision_orb PRIVATE vocabulary.cpp loop_detector.cpp)
target_compile_definitions(wisp_plugin_vision_orb PRIVATE
                           WISP_VISION_ORB_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_library(wisp_vision_orb_loop STATIC vocabulary.cpp loop_detector.cpp frame.cpp
            orb_extractor.cpp map.cpp matcher.cpp pose_optimizer.cpp depth_icp.cpp
            guess_error.cpp wifi_fingerprint.cpp loop_gate.cpp depth_fallback.cpp)
target_link_libraries(wisp_vision_orb_loop PUBLIC wisp_core ${OpenCV_LIBS} ${CMAKE_DL_LIBS})
target_include_directories(wisp_vision_orb_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(wisp_vision_orb_loop PRIVATE
                           WISP_VISION_ORB_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_executable(wisp_train_vocabulary tools/train_vocabulary.cpp)
target_link_libraries(wisp_train_vocabulary PRIVATE wisp_vision_orb_loop)
set_target_properties(wisp_train_vocabulary PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS wisp_train_vocabulary RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The vocabulary lives next to the plugin: <plugin dir>/vision_orb/orb_vocabulary.bin, in the
# build tree and in the install tree (find_vocabulary() looks there first).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vocabulary/orb_vocabulary.bin)
  configure_file(vocabulary/orb_vocabulary.bin ${WISP_BUILD_PLUGIN_DIR}/vision_orb/orb_vocabulary.bin COPYONLY)
  install(FILES vocabulary/orb_vocabulary.bin DESTINATION ${WISP_INSTALL_PLUGIN_DIR}/vision_orb)
endif()
