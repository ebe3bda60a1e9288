wisp_add_plugin(ujiindoorloc SOURCES uji_source.cpp uji_options.cpp uji_file.cpp)
