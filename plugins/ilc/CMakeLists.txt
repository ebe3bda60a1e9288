wisp_add_plugin(ilc SOURCES ilc_source.cpp ilc_options.cpp path_file.cpp walk_selection.cpp odometry_emulation.cpp)
