wisp_add_plugin(herolab SOURCES herolab_source.cpp herolab_options.cpp datalog.cpp)
