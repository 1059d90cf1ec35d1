flexid_test(test_tracker SOURCES
  calibration_test.cc
  camera_model_test.cc
  perspective_camera_test.cc
  footage_test.cc
  track_cli_test.cc
  tracking_test.cc
  track_footage_test.cc
  track_camera_cli_test.cc
  render_test.cc
  hard_footage_test.cc
  repeated_frames_test.cc
  stereo_test.cc
  stereo_track_cli_test.cc
  stereo_calibrate_cli_test.cc
  LIBS flexid::tracker flexid_footage_builtin opencv_imgcodecs opencv_videoio nlohmann_json::nlohmann_json)
add_dependencies(test_tracker flexid)
