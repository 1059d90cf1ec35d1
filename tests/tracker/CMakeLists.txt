flexid_test(test_tracker SOURCES
  calibration_test.cc
  render_test.cc
  LIBS flexid::tracker)
