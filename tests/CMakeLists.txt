find_package(GTest REQUIRED)
include(GoogleTest)
# One executable per test file, so that a module's tests build and run alone.
file(GLOB ROCKCUT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${ROCKCUT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rockcut_core GTest::gtest_main)
  if(ROCKCUT_RENDER)
    target_link_libraries(${name} PRIVATE rockcut_render)
  endif()
  target_compile_definitions(${name} PRIVATE
    ROCKCUT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    ROCKCUT_BINARY="$<TARGET_FILE:rockcut>")
  add_dependencies(${name} rockcut)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endforeach()
file(GLOB ROCKCUT_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.py)
