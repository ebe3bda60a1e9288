find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(ZLIB REQUIRED)
wisp_add_plugin(codec_png SOURCES codec_png.cpp codec_png_options.cpp png_io.cpp jpeg_io.cpp
                LIBRARIES PNG::PNG JPEG::JPEG ZLIB::ZLIB)
