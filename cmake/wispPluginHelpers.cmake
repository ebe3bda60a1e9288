# wisp_add_plugin(<name> SOURCES <files...> [LIBRARIES <targets...>])
#
# Builds one wisp plugin: a shared library named wisp_plugin_<name>.so that links wisp::core
# (which carries the include path and the Eigen alignment flags core was built with). In the
# wisp tree it lands in build/plugins/ and installs to <prefix>/lib/wisp/plugins; out of tree
# it lands in the caller's build folder, which a YAML `plugin_path:` or $WISP_PLUGIN_PATH names.
function(wisp_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "wisp_add_plugin(${name}): SOURCES is required")
  endif()
  set(target wisp_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET wisp_core)
    target_link_libraries(${target} PRIVATE wisp_core ${ARG_LIBRARIES})
  else()
    target_link_libraries(${target} PRIVATE wisp::core ${ARG_LIBRARIES})
  endif()
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME wisp_plugin_${name}
                                             CXX_VISIBILITY_PRESET hidden)
  if(DEFINED WISP_BUILD_PLUGIN_DIR)
    set_target_properties(${target} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY ${WISP_BUILD_PLUGIN_DIR}
      INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${target} LIBRARY DESTINATION ${WISP_INSTALL_PLUGIN_DIR})
  endif()
endfunction()
