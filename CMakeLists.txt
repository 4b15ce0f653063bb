# rockcut: 2D bonded-particle DEM of rock cutting by a roadheader pick.
cmake_minimum_required(VERSION 3.20)
project(rockcut VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(ROCKCUT_NATIVE "Build with -march=native (benchmarks only; not portable)" OFF)
option(ROCKCUT_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(ROCKCUT_WERROR "Treat compiler warnings as errors (CI builds with it)" OFF)
option(ROCKCUT_VALIDATE "Enable O(N) consistency checks in the engine" OFF)
option(ROCKCUT_RENDER "Build the OSMesa renderer" ON)
option(ROCKCUT_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(ROCKCUT_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(ROCKCUT_FUZZ "Build the libFuzzer target (needs clang)" OFF)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)

# Flags shared by every target of ours.
add_library(rockcut_flags INTERFACE)
# No FMA contraction: the same bits on every build of the same ISA, and a scalar
# path that agrees with the vector one.
target_compile_options(rockcut_flags INTERFACE -Wall -Wextra -Wno-missing-field-initializers -ffp-contract=off)
if(ROCKCUT_WERROR)
  target_compile_options(rockcut_flags INTERFACE -Werror)
endif()
if(ROCKCUT_NATIVE)
  target_compile_options(rockcut_flags INTERFACE -march=native)
endif()
if(ROCKCUT_SANITIZE)
  target_compile_options(rockcut_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  # GCC's -Wmaybe-uninitialized misreads sanitizer-instrumented code (GCC 12: std::regex's
  # std::function moves in libstdc++ itself); the Release build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(rockcut_flags INTERFACE -Wno-maybe-uninitialized)
  endif()
  target_link_options(rockcut_flags INTERFACE -fsanitize=address,undefined)
endif()
if(ROCKCUT_VALIDATE)
  target_compile_definitions(rockcut_flags INTERFACE ROCKCUT_VALIDATE=1)
endif()

# Version and git hash recorded in every output.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE ROCKCUT_GIT_HASH
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ROCKCUT_GIT_HASH)
  set(ROCKCUT_GIT_HASH "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    RESULT_VARIABLE ROCKCUT_DIRTY ERROR_QUIET)
  if(ROCKCUT_DIRTY)
    set(ROCKCUT_GIT_HASH "${ROCKCUT_GIT_HASH}-dirty")
  endif()
endif()

include(cmake/layers.cmake)
# One library per layer, each linking only the layers below it (ARCHITECTURE.md).
foreach(layer kernels engine io setup analysis drivers studies)
  add_subdirectory(${layer})
endforeach()
if(ROCKCUT_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(tools)
if(ROCKCUT_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROCKCUT_BENCH)
  add_subdirectory(bench)
endif()
if(ROCKCUT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
