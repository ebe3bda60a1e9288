# libFuzzer targets, one per decoder (RVL stream, RVL framings incl. ROS compressedDepth, PNG,
# JPEG, codec_zstd's stream) and for the config loader, the text and dataset readers and the
# plugin descriptor check, instrumented with ASan + UBSan, and a seed-corpus generator that
# crops real frames (run_fuzz.sh seeds the text targets). Each target compiles only the
# sources it exercises.
#   cmake -S . -B build-fuzz -G Ninja -DWISP_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++
#   ninja -C build-fuzz fuzz_run          # every target for FUZZ_SECONDS (default 60) each
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WISP_FUZZ=ON needs clang: -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

set(_plugins ${PROJECT_SOURCE_DIR}/plugins)
set(_includes ${PROJECT_SOURCE_DIR}/core/include ${_plugins}/codec_rvl ${_plugins}/codec_png
              ${_plugins}/codec_zstd)
set(_rvl ${_plugins}/codec_rvl/rvl.cpp ${_plugins}/codec_rvl/framing.cpp)
set(_png ${_plugins}/codec_png/png_io.cpp ${_plugins}/codec_png/jpeg_io.cpp)
set(_zstd ${_plugins}/codec_zstd/zstd_stream.cpp ${_plugins}/codec_zstd/planes.cpp)
set(_libs ZLIB::ZLIB PNG::PNG JPEG::JPEG PkgConfig::ZSTD)
# wisp's error types keep their vtables in core (error.cpp); compile just that, not all of core.
if(EXISTS ${PROJECT_SOURCE_DIR}/core/src/error.cpp)
  list(APPEND _zstd ${PROJECT_SOURCE_DIR}/core/src/error.cpp)
endif()
set(_sanitize -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
              -fno-omit-frame-pointer -g -O1)

set(_targets)
foreach(_t rvl_stream rvl_framing png_decode jpeg_decode zstd_stream)
  add_executable(fuzz_${_t} fuzz_${_t}.cpp ${_rvl} ${_png} ${_zstd})
  target_include_directories(fuzz_${_t} PRIVATE ${_includes})
  target_compile_options(fuzz_${_t} PRIVATE ${_sanitize})
  target_link_options(fuzz_${_t} PRIVATE ${_sanitize})
  target_link_libraries(fuzz_${_t} PRIVATE ${_libs})
  list(APPEND _targets fuzz_${_t})
endforeach()

# Core's readers of hostile text: the config loader (YAML, includes, --set) and the line
# readers of data files, each with just the core sources it runs.
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
set(_core ${PROJECT_SOURCE_DIR}/core/src)
add_executable(fuzz_config_loader fuzz_config_loader.cpp ${_core}/config.cpp ${_core}/limits.cpp
               ${_core}/error.cpp ${_core}/log.cpp)
target_link_libraries(fuzz_config_loader PRIVATE yaml-cpp)
add_executable(fuzz_text_readers fuzz_text_readers.cpp ${_core}/text_reader.cpp
               ${_core}/trajectory_io.cpp ${_core}/limits.cpp ${_core}/error.cpp)
target_link_libraries(fuzz_text_readers PRIVATE Eigen3::Eigen)
add_executable(fuzz_dataset_readers fuzz_dataset_readers.cpp
               ${_plugins}/ilc/path_file.cpp ${_plugins}/ujiindoorloc/uji_file.cpp
               ${_plugins}/herolab/datalog.cpp ${_plugins}/wifi_csv/csv_log.cpp
               ${_plugins}/rgbd_7scenes/pose_file.cpp
               ${_core}/text_reader.cpp ${_core}/wifi_scan_checks.cpp ${_core}/limits.cpp
               ${_core}/error.cpp)
target_include_directories(fuzz_dataset_readers PRIVATE ${_plugins}/ilc ${_plugins}/ujiindoorloc
                                                        ${_plugins}/herolab ${_plugins}/wifi_csv
                                                        ${_plugins}/rgbd_7scenes)
target_link_libraries(fuzz_dataset_readers PRIVATE Eigen3::Eigen)
# The loader's check of a plugin descriptor, as a pure function (no library is loaded); the
# JSON library is its oracle for what `wisp plugins --json` can write.
add_executable(fuzz_plugin_descriptor fuzz_plugin_descriptor.cpp
               ${_core}/plugin_descriptor_check.cpp)
target_include_directories(fuzz_plugin_descriptor PRIVATE ${_core})
target_link_libraries(fuzz_plugin_descriptor PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
foreach(_t config_loader text_readers dataset_readers plugin_descriptor)
  target_include_directories(fuzz_${_t} PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
  target_compile_definitions(fuzz_${_t} PRIVATE EIGEN_MAX_ALIGN_BYTES=16)
  target_compile_options(fuzz_${_t} PRIVATE ${_sanitize})
  target_link_options(fuzz_${_t} PRIVATE ${_sanitize})
  list(APPEND _targets fuzz_${_t})
endforeach()

add_executable(fuzz_seed_corpus seed_corpus.cpp ${_rvl} ${_png} ${_zstd})
target_include_directories(fuzz_seed_corpus PRIVATE ${_includes})
target_link_libraries(fuzz_seed_corpus PRIVATE ${_libs})

get_filename_component(_data ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
set(FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs in fuzz_run")
add_custom_target(fuzz_run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${CMAKE_CURRENT_BINARY_DIR} ${_data}
          ${FUZZ_SECONDS} ${_targets}
  DEPENDS ${_targets} fuzz_seed_corpus
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  USES_TERMINAL)
