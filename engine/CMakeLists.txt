# The engine: state, neighbour search, forces, the step and its diagnostics.
# OpenMP and the standard library only: no file format reaches it.
add_library(rockcut_engine STATIC
  affinity.cpp balance.cpp contacts.cpp diagnostics.cpp energy.cpp engine.cpp engine_step.cpp forces.cpp isa.cpp
  neighbor.cpp order.cpp
  plan.cpp
  state.cpp validate.cpp walls.cpp)
target_link_libraries(rockcut_engine PUBLIC rockcut_kernels OpenMP::OpenMP_CXX)
add_dependencies(rockcut_engine rockcut_kernels_check)
rockcut_layer(rockcut_engine engine MAY_INCLUDE kernels FORBID ${ROCKCUT_NO_IO_HEADERS})

# The step's hot loops, compiled once per instruction set; engine/isa.cpp picks one at
# run time (the binary stays portable). -fno-math-errno lets GCC vectorise std::sqrt
# (the argument is never negative); -fno-trapping-math lets it evaluate both arms of a
# select in SIMD lanes (it would not speculate an add that could raise a flag). Neither
# changes a value: no reassociation, no FMA (-ffp-contract=off, rockcut_flags), signed
# zeros kept. The same bits on every ISA (tests/engine/test_golden.cpp, EngineGoldenIsa).
set(ROCKCUT_SIMD_ISAS baseline)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT ROCKCUT_NATIVE)
  list(APPEND ROCKCUT_SIMD_ISAS avx2 avx512)
endif()
set(ROCKCUT_SIMD_FLAGS_baseline "")
set(ROCKCUT_SIMD_FLAGS_avx2 -march=x86-64-v3)
set(ROCKCUT_SIMD_FLAGS_avx512 -march=x86-64-v4 -mprefer-vector-width=512)
foreach(isa ${ROCKCUT_SIMD_ISAS})
  add_library(rockcut_step_${isa} OBJECT step_kernels.cpp disc_kernels.cpp)
  target_link_libraries(rockcut_step_${isa} PRIVATE rockcut_kernels OpenMP::OpenMP_CXX)
  target_compile_definitions(rockcut_step_${isa} PRIVATE ROCKCUT_SIMD_NS=${isa})
  target_compile_options(rockcut_step_${isa} PRIVATE -fno-math-errno -fno-trapping-math
    ${ROCKCUT_SIMD_FLAGS_${isa}})
  target_sources(rockcut_engine PRIVATE $<TARGET_OBJECTS:rockcut_step_${isa}>)
  string(TOUPPER ${isa} ISA)
  if(NOT isa STREQUAL "baseline")
    target_compile_definitions(rockcut_engine PRIVATE ROCKCUT_HAVE_${ISA}=1)
  endif()
endforeach()
