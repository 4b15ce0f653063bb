# Header-only maths: the standard library alone.
add_library(rockcut_kernels INTERFACE)
target_include_directories(rockcut_kernels INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(rockcut_kernels INTERFACE rockcut_flags)
# An interface library builds nothing, so its check hangs on a target of its own that
# the engine waits for.
add_custom_target(rockcut_kernels_check)
rockcut_layer(rockcut_kernels_check kernels MAY_INCLUDE "" FORBID ${ROCKCUT_NO_IO_HEADERS} omp.h)
