flexid_test(test_apps SOURCES
  cli_test.cc
  footage_module_test.cc
  cli_hints_test.cc
  edit_distance_test.cc
  yaml_ranges_test.cc
  track_csv_test.cc
  calibration_yaml_test.cc
  plate_cli_test.cc
  synth_test.cc
  report_test.cc
  report_run_test.cc
  plate_run_test.cc
  camera_observation_test.cc
  report_plate_test.cc
  report_charts_test.cc
  report_honesty_test.cc
  report_experiment_test.cc
  batch_test.cc
  stereo_cli_test.cc
  stereo_run_test.cc
  LIBS flexid_cli flexid_footage_builtin opencv_imgcodecs)
add_dependencies(test_apps flexid)

# The report's charting library fetched without npm (no network): an empty library and the reason.
add_test(NAME report_chart_assets_without_npm
  COMMAND ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/apps/report/chart_assets.cmake
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/report_chart_assets_without_npm
          -P ${CMAKE_CURRENT_SOURCE_DIR}/report_chart_assets_test.cmake)

# The binary starts without OpenCV's videoio and imgcodecs: they are in the footage module.
add_test(NAME FootageModuleLinks
  COMMAND ${CMAKE_COMMAND} -DFLEXID=$<TARGET_FILE:flexid> -DMODULE=$<TARGET_FILE:flexid_footage>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/footage_module_links_test.cmake)

# Hostile input: the calibration from two points, limits before allocation, interrupted runs, and
# the inputs the fuzzers found.
flexid_test(test_apps_robust SOURCES
  calibrate_points_test.cc
  limits_test.cc
  fuzz_findings_test.cc
  interrupt_test.cc
  report_segments_test.cc
  LIBS flexid_cli flexid_footage_builtin)
add_dependencies(test_apps_robust flexid)
