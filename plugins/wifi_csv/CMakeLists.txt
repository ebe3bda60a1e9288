wisp_add_plugin(wifi_csv SOURCES wifi_csv_source.cpp wifi_csv_options.cpp csv_log.cpp)
