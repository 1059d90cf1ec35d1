flexid_library(tracker
  SOURCES
    src/calibration.cc
  PUBLIC_DEPENDS opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d)
# Synthetic footage: the renderer and the footage writer (issue 6).
target_sources(flexid_tracker PRIVATE src/render.cc src/video_writer.cc)
