# libFuzzer targets of the parsers (scene, checkpoint, specimen, material), for
# -DROCKCUT_FUZZ=ON with a clang compiler (cmake -DCMAKE_CXX_COMPILER=clang++-14
# -DROCKCUT_FUZZ=ON). Without CMake, tests/fuzz/run.sh builds the same targets with
# clang++-14 directly (that is what ctest's fuzz label runs); keep the source lists equal.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ROCKCUT_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
set(R ${PROJECT_SOURCE_DIR})
set(fuzz_config_sources ${R}/io/config.cpp ${R}/io/config_write.cpp ${R}/io/toml_guard.cpp
  ${R}/io/read_file.cpp)
set(fuzz_checkpoint_sources ${R}/io/checkpoint.cpp ${R}/io/checkpoint_check.cpp
  ${R}/io/atomic_file.cpp ${R}/io/read_file.cpp ${R}/engine/state.cpp ${R}/engine/walls.cpp
  ${R}/engine/contacts.cpp)
set(fuzz_specimen_sources ${R}/setup/specimen_file.cpp ${R}/io/atomic_file.cpp
  ${R}/io/read_file.cpp)
set(fuzz_material_sources ${R}/setup/material_io.cpp ${R}/io/atomic_file.cpp ${R}/io/config.cpp
  ${R}/io/config_write.cpp ${R}/io/toml_guard.cpp ${R}/io/read_file.cpp)
foreach(t fuzz_config fuzz_checkpoint fuzz_specimen fuzz_material)
  add_executable(${t} ${t}.cpp ${${t}_sources})
  target_include_directories(${t} PRIVATE ${R})
  # NDEBUG as in Release: toml++ 3.3.0 has debug-only assertions its release code handles.
  target_compile_definitions(${t} PRIVATE NDEBUG)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${t} PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
endforeach()
