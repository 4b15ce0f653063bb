file(GLOB ROCKCUT_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rockcut ${ROCKCUT_TOOL_SOURCES})
target_link_libraries(rockcut PRIVATE rockcut_core CLI11::CLI11)
if(ROCKCUT_RENDER)
  target_link_libraries(rockcut PRIVATE rockcut_render)
  target_compile_definitions(rockcut PRIVATE ROCKCUT_HAVE_RENDER=1)
endif()
# The README promises build/rockcut.
set_target_properties(rockcut PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
