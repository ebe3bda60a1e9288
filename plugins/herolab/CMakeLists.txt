wisp_add_plugin(herolab SOURCES herolab_source.cpp datalog.cpp)
