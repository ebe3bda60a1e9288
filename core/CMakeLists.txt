# libwisp_core: the public API (include/wisp), the runtime, loader, config, graph backend,
# evaluation and reports. The `wisp` command is a thin main() over it.
file(GLOB_RECURSE WISP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(wisp_core SHARED ${WISP_CORE_SOURCES})
add_library(wisp::core ALIAS wisp_core)
set_target_properties(wisp_core PROPERTIES EXPORT_NAME core OUTPUT_NAME wisp_core
                                           VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(wisp_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Core and every plugin must agree on Eigen's alignment; the loader checks it too.
target_compile_definitions(wisp_core PUBLIC EIGEN_MAX_ALIGN_BYTES=16
  PRIVATE WISP_BUILD_PLUGIN_DIR="${WISP_BUILD_PLUGIN_DIR}"
          WISP_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${WISP_INSTALL_PLUGIN_DIR}")
target_link_libraries(wisp_core
  PUBLIC Eigen3::Eigen Ceres::ceres Boost::boost Boost::filesystem ${CMAKE_DL_LIBS}
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json OpenSSL::Crypto)
target_compile_options(wisp_core PRIVATE -Wall -Wextra)

find_package(Git QUIET)
execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE WISP_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT WISP_GIT_COMMIT)
  set(WISP_GIT_COMMIT unknown)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/provenance.cpp PROPERTIES
  COMPILE_DEFINITIONS WISP_GIT_COMMIT="${WISP_GIT_COMMIT}")

add_executable(wisp app/main.cpp)
target_link_libraries(wisp PRIVATE wisp_core nlohmann_json::nlohmann_json)
target_include_directories(wisp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(wisp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set_target_properties(wisp_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

install(TARGETS wisp_core EXPORT wispTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS wisp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/wisp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
