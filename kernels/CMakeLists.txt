# Header-only maths: depends on the standard library alone.
add_library(rockcut_kernels INTERFACE)
target_include_directories(rockcut_kernels INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(rockcut_kernels INTERFACE rockcut_flags)
