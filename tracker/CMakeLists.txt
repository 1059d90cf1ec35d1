flexid_library(tracker
  SOURCES
    src/calibration.cc
    src/camera_model.cc
    src/checkerboard.cc
    src/perspective_camera.cc
    src/footage.cc
    src/photron.cc
    src/target.cc
    src/track_footage.cc
    src/tracker.cc
  PUBLIC_DEPENDS opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d)
# Synthetic footage: the renderer and the footage writer.
target_sources(flexid_tracker PRIVATE src/render.cc src/video_writer.cc)
