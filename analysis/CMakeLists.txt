# Pure functions of a state: fragments, chips, crushing zone, stages, analytical forces;
# statistics over ensembles of seeds (bootstrap intervals, seeds needed).
add_library(rockcut_analysis STATIC
  analytical.cpp cut_analysis.cpp cut_stages.cpp ensemble_stats.cpp force_peaks.cpp fragments.cpp
  outlined_chip.cpp)
target_link_libraries(rockcut_analysis PUBLIC rockcut_setup nlohmann_json::nlohmann_json)
rockcut_layer(rockcut_analysis analysis MAY_INCLUDE kernels engine setup
  FORBID toml++ hdf5 H5 CLI GL png ft2build)
