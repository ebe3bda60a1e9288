find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
wisp_add_plugin(codec_zstd SOURCES codec_zstd.cpp codec_zstd_options.cpp zstd_stream.cpp planes.cpp LIBRARIES PkgConfig::ZSTD)
