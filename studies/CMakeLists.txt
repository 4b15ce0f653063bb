# Tables of runs: sweeps, the paper's studies, trend checks, the paper's numbers.
add_library(rockcut_studies STATIC
  accuracy.cpp long_cut_study.cpp named_study.cpp report_study.cpp report_trends.cpp reproduce.cpp sweep.cpp
  sweep_run.cpp verification.cpp verification_checks.cpp verification_lattice.cpp)
target_link_libraries(rockcut_studies PUBLIC rockcut_drivers)
target_compile_definitions(rockcut_studies PRIVATE ROCKCUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rockcut_layer(rockcut_studies studies MAY_INCLUDE kernels engine io setup analysis drivers
  FORBID CLI GL png ft2build)
