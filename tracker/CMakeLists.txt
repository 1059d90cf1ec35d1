flexid_library(tracker
  SOURCES
    src/calibration.cc
    src/camera_model.cc
    src/checkerboard.cc
    src/stereo_calibration.cc
    src/triangulation.cc
    src/disk_image.cc
    src/stereo_track.cc
    src/perspective_camera.cc
    src/footage.cc
    src/footage_io.cc
    src/photron.cc
    src/target.cc
    src/track_footage.cc
    src/tracker.cc
    src/repeated_frames.cc
  PUBLIC_DEPENDS opencv_core opencv_imgproc opencv_calib3d
  PRIVATE_DEPENDS ${CMAKE_DL_LIBS})
# Synthetic footage: the renderer and the footage writer.
target_sources(flexid_tracker PRIVATE src/render.cc src/video_writer.cc)

# Where the footage module is looked for after the executable's own folder: the libdir beside the
# bindir (wherever `cmake --install --prefix` puts them), then the libdir configured here.
file(RELATIVE_PATH flexid_bindir_to_libdir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_source_files_properties(src/footage_io.cc PROPERTIES COMPILE_DEFINITIONS
  "FLEXID_BINDIR_TO_LIBDIR=\"${flexid_bindir_to_libdir}\";FLEXID_INSTALL_LIBDIR=\"${CMAKE_INSTALL_FULL_LIBDIR}\"")

# The codecs (OpenCV's videoio and imgcodecs): flexid_tracker and the flexid binary never link them;
# libflexid_footage.so holds them and is loaded with dlopen on first use (footage_io.h).
add_library(flexid_footage_opencv STATIC src/footage_opencv.cc)
set_target_properties(flexid_footage_opencv PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(flexid_footage_opencv PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(flexid_footage_opencv PUBLIC opencv_core opencv_imgcodecs opencv_videoio PRIVATE flexid_options)

# The module, built next to the flexid binary (the first place it is looked for) and installed in the libdir.
add_library(flexid_footage MODULE src/footage_module.cc)
set_target_properties(flexid_footage PROPERTIES OUTPUT_NAME flexid_footage
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
target_link_libraries(flexid_footage PRIVATE flexid_footage_opencv flexid_options)
install(TARGETS flexid_footage LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# For programs that link the codecs directly (the test suites): installs them before main().
add_library(flexid_footage_builtin OBJECT src/footage_builtin.cc)
target_link_libraries(flexid_footage_builtin PUBLIC flexid_footage_opencv flexid::tracker PRIVATE flexid_options)
