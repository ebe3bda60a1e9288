# The simulator: world model, textures, lighting/occluders, radio, renderer, odometry,
# trajectory, export; OpenCV only for PNG I/O and resizing (the renderer needs none of it).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
wisp_add_plugin(sim
  SOURCES sim_source.cpp sim_options.cpp world.cpp texture.cpp lighting.cpp shadowing_field.cpp radio.cpp
          renderer.cpp odometry_model.cpp trajectory.cpp export.cpp world_svg.cpp
  LIBRARIES ${OpenCV_LIBS})
target_include_directories(wisp_plugin_sim PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(wisp_plugin_sim PRIVATE -Wall -Wextra)
