# rockcut: one library per folder, and the includes each folder may use.
#
# rockcut_layer(TARGET DIR MAY_INCLUDE <folders> [FORBID <header prefixes>]) lets the
# files of DIR include headers of DIR and of the folders listed, nothing else, and
# none of the system headers that start with a FORBID prefix. The check runs at build
# time before the target compiles (cmake/check_layers.cmake), so an include against
# the layers fails the build with the file and the include named. ARCHITECTURE.md
# draws the graph.
set(ROCKCUT_LAYER_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/check_layers.cmake)

function(rockcut_layer target dir)
  cmake_parse_arguments(L "" "" "MAY_INCLUDE;FORBID" ${ARGN})
  file(GLOB files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp
       ${PROJECT_SOURCE_DIR}/${dir}/*.hpp)
  set(config ${CMAKE_CURRENT_BINARY_DIR}/${target}_layer.cmake)
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/${target}_layer.stamp)
  file(WRITE ${config}
       "set(DIR \"${dir}\")\nset(ALLOWED \"${dir};${L_MAY_INCLUDE}\")\n"
       "set(FORBID \"${L_FORBID}\")\nset(FILES \"${files}\")\n"
       "set(ROOT \"${PROJECT_SOURCE_DIR}\")\nset(STAMP \"${stamp}\")\n")
  add_custom_command(OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -DCONFIG=${config} -P ${ROCKCUT_LAYER_SCRIPT}
    DEPENDS ${files} ${config} ${ROCKCUT_LAYER_SCRIPT}
    COMMENT "Checking that ${dir}/ includes only ${dir}/ ${L_MAY_INCLUDE}"
    VERBATIM)
  add_custom_target(${target}_layer DEPENDS ${stamp})
  add_dependencies(${target} ${target}_layer)
endfunction()

# What the engine must never see: it is OpenMP and the standard library only, so it
# can be built, tested and ported (a GPU later) without any file format.
set(ROCKCUT_NO_IO_HEADERS toml++ nlohmann hdf5 H5 CLI GL png ft2build freetype Eigen)
