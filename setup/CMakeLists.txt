# Building a model: specimens, bonds, the pick outline, material files.
add_library(rockcut_setup STATIC bonds.cpp disc_source.cpp lattice.cpp material_io.cpp pick.cpp
  specimen.cpp specimen_file.cpp)
target_link_libraries(rockcut_setup PUBLIC rockcut_io)
# The shipped materials/ are found from the source tree when not in the working folder.
target_compile_definitions(rockcut_setup PRIVATE ROCKCUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rockcut_layer(rockcut_setup setup MAY_INCLUDE kernels engine io FORBID CLI GL png ft2build)
