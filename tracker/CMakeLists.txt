flexid_library(tracker
  SOURCES
    src/calibration.cc
  PUBLIC_DEPENDS opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d)
