# libFuzzer target of the scene parser, for -DROCKCUT_FUZZ=ON with a clang compiler
# (cmake -DCMAKE_CXX_COMPILER=clang++-14 -DROCKCUT_FUZZ=ON). Needs, in the top-level
# CMakeLists.txt:  if(ROCKCUT_FUZZ) add_subdirectory(tests/fuzz) endif()
# Without CMake, tests/fuzz/run.sh builds the same target with clang++-14 directly.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ROCKCUT_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
add_executable(fuzz_config fuzz_config.cpp ${PROJECT_SOURCE_DIR}/io/config.cpp)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR})
# NDEBUG as in Release: toml++ 3.3.0 has debug-only assertions its release code handles.
target_compile_definitions(fuzz_config PRIVATE NDEBUG)
target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_config PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
