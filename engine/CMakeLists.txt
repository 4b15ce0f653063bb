# The engine: state, neighbour search, forces, the step and its diagnostics.
# OpenMP and the standard library only: no file format reaches it.
add_library(rockcut_engine STATIC
  contacts.cpp diagnostics.cpp engine.cpp forces.cpp neighbor.cpp state.cpp walls.cpp)
target_link_libraries(rockcut_engine PUBLIC rockcut_kernels OpenMP::OpenMP_CXX)
add_dependencies(rockcut_engine rockcut_kernels_check)
rockcut_layer(rockcut_engine engine MAY_INCLUDE kernels FORBID ${ROCKCUT_NO_IO_HEADERS})
