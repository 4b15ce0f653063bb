find_package(GTest REQUIRED)
include(GoogleTest)
# Every test program's main (tests/support/test_main.cpp): a folder of its own for the
# files it writes, removed when its tests pass.
add_library(rockcut_test_main STATIC support/test_main.cpp)
target_link_libraries(rockcut_test_main PUBLIC GTest::gtest)
# The folders mirror the sources; one executable per test file, so that a module's tests
# build and run alone. Labels (ctest -L):
#   unit       tests/<layer>/: the libraries alone, no rockcut binary (ctest -L unit)
#   system     tests/system/: the rockcut program as a user runs it
#   reproduce  tests/system/test_reproduce.cpp: the quick paper reproduction (rockcut binary)
#   fuzz       the bounded libFuzzer runs of the scene, checkpoint, specimen and material parsers
#   faults     tests/system/test_faults.cpp: full disks, failed writes, kills, busy folders
#              (rockcut binary; the tmpfs cases need root and skip without it)
#              tests/system/test_bad_input.cpp: bad input and crafted files (rockcut binary)
#   verification  the verification suite of scene files (rockcut verify)
function(rockcut_test src label)
  set(timeout 300)
  if(ARGC GREATER 2)
    set(timeout ${ARGV2})
  endif()
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE rockcut_studies rockcut_test_main)
  if(ROCKCUT_SANITIZE)
    # The sanitizers check the libraries, built with the preset's optimisation; a test's own
    # code does little work, and unoptimised it compiles in 0.6 of the time.
    target_compile_options(${name} PRIVATE -O0)
  elseif(CMAKE_BUILD_TYPE STREQUAL "Release")
    # The same in Release: the tests time nothing, and at -O1 a test file compiles in 0.6
    # of the time at -O3 (test_h5_results.cpp: 13.0 s against 21.1 s). The libraries and
    # the rockcut program they test stay at -O3.
    target_compile_options(${name} PRIVATE -O1)
  endif()
  if(ROCKCUT_RENDER)
    target_link_libraries(${name} PRIVATE rockcut_render)
  endif()
  target_compile_definitions(${name} PRIVATE
    ROCKCUT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    ROCKCUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT label STREQUAL "unit")
    target_compile_definitions(${name} PRIVATE ROCKCUT_BINARY="$<TARGET_FILE:rockcut>")
    add_dependencies(${name} rockcut)
  endif()
  # The fuzz run is the longest test (it builds its targets first): a high cost makes
  # `ctest -j` start it first rather than leave it alone at the end.
  set(cost 1)
  if(label STREQUAL "fuzz")
    set(cost 1000)
  endif()
  # One thread a test unless it asks for more (omp_set_num_threads, --threads): `ctest -j`
  # runs as many tests as there are cores, and a test of two threads whose other core is
  # busy spins at its barriers (a settled-block test on a busy 2-core VM: 37 s on two
  # threads, 2.4 s on one). The tests of the thread count set it themselves.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${timeout} LABELS "${label}" COST ${cost} ENVIRONMENT OMP_NUM_THREADS=1)
  if(label STREQUAL "unit")
    add_dependencies(unit_tests ${name})
  endif()
endfunction()
# `cmake --build DIR --target unit_tests` builds what `ctest -L unit` runs, and not the
# rockcut program or the benchmarks (the sanitizer build of .ci/run).
add_custom_target(unit_tests)

foreach(layer kernels engine io setup analysis drivers studies)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/test_*.cpp)
  foreach(src ${srcs})
    rockcut_test(${src} unit)
  endforeach()
endforeach()
if(ROCKCUT_RENDER)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/test_*.cpp)
  foreach(src ${srcs})
    rockcut_test(${src} unit)
  endforeach()
endif()
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/system/test_*.cpp)
list(REMOVE_ITEM srcs ${CMAKE_CURRENT_SOURCE_DIR}/system/test_reproduce.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/system/test_faults.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/system/test_bad_input.cpp)
foreach(src ${srcs})
  rockcut_test(${src} system)
endforeach()
rockcut_test(${CMAKE_CURRENT_SOURCE_DIR}/system/test_reproduce.cpp reproduce)
rockcut_test(${CMAKE_CURRENT_SOURCE_DIR}/system/test_faults.cpp faults)
rockcut_test(${CMAKE_CURRENT_SOURCE_DIR}/system/test_bad_input.cpp faults)
# A first run compiles the four fuzz targets with sanitizers (minutes on 2 cores); later runs
# recompile only what changed, and fuzz for 48 s.
rockcut_test(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/test_fuzz_parsers.cpp fuzz 1200)

# The verification suite (verification/README.md): every case within its tolerance, and the
# README's table the one this build measures (label verification).
add_test(NAME Verification.Suite
  COMMAND rockcut verify ${PROJECT_SOURCE_DIR}/verification
          --out ${CMAKE_CURRENT_BINARY_DIR}/verification
          --check-readme ${PROJECT_SOURCE_DIR}/verification/README.md)
set_tests_properties(Verification.Suite PROPERTIES LABELS verification TIMEOUT 300
  ENVIRONMENT OMP_NUM_THREADS=1)
