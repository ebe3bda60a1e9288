find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
wisp_add_plugin(rgbd_7scenes SOURCES sevenscenes_source.cpp sevenscenes_options.cpp pose_file.cpp LIBRARIES ${OpenCV_LIBS})
target_include_directories(wisp_plugin_rgbd_7scenes PRIVATE ${OpenCV_INCLUDE_DIRS})
