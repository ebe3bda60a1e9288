find_package(ZLIB REQUIRED)  # crc32 of the wisp framing
wisp_add_plugin(codec_rvl SOURCES codec_rvl.cpp codec_rvl_options.cpp rvl.cpp framing.cpp LIBRARIES ZLIB::ZLIB)
