flexid_test(test_apps SOURCES
  cli_test.cc
  track_csv_test.cc
  calibration_yaml_test.cc
  plate_cli_test.cc
  synth_test.cc
  report_test.cc
  report_run_test.cc
  plate_run_test.cc
  camera_observation_test.cc
  LIBS flexid_cli)
add_dependencies(test_apps flexid)
