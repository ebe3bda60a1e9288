wisp_add_plugin(sim SOURCES sim_source.cpp trajectory.cpp)
