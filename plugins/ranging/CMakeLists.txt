wisp_add_plugin(ranging SOURCES ranging_sensor.cpp ranging_options.cpp)
