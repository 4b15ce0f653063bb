file(GLOB ROCKCUT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rockcut_core STATIC ${ROCKCUT_CORE_SOURCES})
target_include_directories(rockcut_core PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(rockcut_core PUBLIC rockcut_kernels OpenMP::OpenMP_CXX
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})
target_compile_definitions(rockcut_core PUBLIC ROCKCUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Only provenance.cpp sees the version and hash, so a new commit recompiles one file.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/provenance.cpp PROPERTIES
  COMPILE_DEFINITIONS "ROCKCUT_VERSION=\"${PROJECT_VERSION}\";ROCKCUT_GIT_HASH=\"${ROCKCUT_GIT_HASH}\"")
