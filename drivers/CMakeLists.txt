# Scene types and what drives them: the registry, box, lab tests, calibration, the cut.
add_library(rockcut_drivers STATIC
  calibrate.cpp cut_run.cpp cut_scene.cpp cut_summary.cpp discs_model.cpp discs_schema.cpp
  energy_report.cpp heldout.cpp
  labtests.cpp scene.cpp scene_box.cpp scene_discs.cpp scene_lab.cpp scene_specimen.cpp)
target_link_libraries(rockcut_drivers PUBLIC rockcut_analysis rockcut_setup rockcut_io)
rockcut_layer(rockcut_drivers drivers MAY_INCLUDE kernels engine io setup analysis
  FORBID CLI GL png ft2build)
