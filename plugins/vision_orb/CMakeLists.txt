find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d calib3d imgcodecs)
wisp_add_plugin(vision_orb SOURCES vision_orb_sensor.cpp orb_extractor.cpp frame.cpp map.cpp
                matcher.cpp pose_optimizer.cpp pnp.cpp local_ba.cpp tracker.cpp self_test.cpp
                LIBRARIES ${OpenCV_LIBS})
target_include_directories(wisp_plugin_vision_orb PRIVATE ${OpenCV_INCLUDE_DIRS})
