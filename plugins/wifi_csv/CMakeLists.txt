wisp_add_plugin(wifi_csv SOURCES wifi_csv_source.cpp csv_log.cpp)
