# Files in and out: scene files, atomic writes, checkpoints, HDF5 results, provenance,
# progress, signals, child processes, and the interface through which a run asks for pictures.
add_library(rockcut_io STATIC
  atomic_file.cpp checkpoint.cpp checkpoint_check.cpp child_process.cpp config.cpp config_write.cpp
  csv_table.cpp h5file.cpp lammps_export.cpp progress.cpp provenance.cpp read_file.cpp
  results_h5.cpp results_reader.cpp results_xdmf.cpp run_lock.cpp signals.cpp toml_guard.cpp
  wall_outline.cpp)
target_include_directories(rockcut_io PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(rockcut_io PUBLIC rockcut_engine tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})
# Only provenance.cpp sees the version and hash, so a new commit recompiles one file.
set_source_files_properties(provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "ROCKCUT_VERSION=\"${PROJECT_VERSION}\";ROCKCUT_GIT_HASH=\"${ROCKCUT_GIT_HASH}\"")
rockcut_layer(rockcut_io io MAY_INCLUDE kernels engine FORBID CLI GL png ft2build)
