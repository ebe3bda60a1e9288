find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
wisp_add_plugin(rgbd_tum SOURCES tum_source.cpp tum_options.cpp LIBRARIES ${OpenCV_LIBS})
target_include_directories(wisp_plugin_rgbd_tum PRIVATE ${OpenCV_INCLUDE_DIRS})
