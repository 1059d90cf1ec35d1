# libFuzzer harnesses for every reader of a user's file (FLEXID_FUZZ=ON, clang only): the top-level
# CMakeLists.txt adds nothing else then. The readers' sources (and the few library sources they call)
# are compiled once into flexid_fuzz_readers with coverage instrumentation, AddressSanitizer and
# UndefinedBehaviorSanitizer; each harness links it. scripts/fuzz.sh builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FLEXID_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14): libFuzzer is clang's")
endif()
set(FLEXID_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)

# What the readers call but no user's byte reaches (the structures' validation and defaults, the
# camera models, the footage codecs): compiled plainly, without optimisation (it is only linked).
add_library(flexid_fuzz_support STATIC
  ${PROJECT_SOURCE_DIR}/ancf/src/cantilever.cc
  ${PROJECT_SOURCE_DIR}/ancf/src/plate.cc
  ${PROJECT_SOURCE_DIR}/ancf/src/plate_element.cc
  ${PROJECT_SOURCE_DIR}/ancf/src/plate_model.cc
  ${PROJECT_SOURCE_DIR}/ancf/src/plate_element_split.cc
  ${PROJECT_SOURCE_DIR}/ancf/src/plate_element_forces.cc
  ${PROJECT_SOURCE_DIR}/ancf/src/plate_residual.cc
  ${PROJECT_SOURCE_DIR}/identify/src/fit_unknowns.cc
  ${PROJECT_SOURCE_DIR}/identify/src/tolerances.cc
  ${PROJECT_SOURCE_DIR}/tracker/src/calibration.cc
  ${PROJECT_SOURCE_DIR}/tracker/src/camera_model.cc
  ${PROJECT_SOURCE_DIR}/tracker/src/perspective_camera.cc
  ${PROJECT_SOURCE_DIR}/tracker/src/footage_io.cc
  ${PROJECT_SOURCE_DIR}/tracker/src/footage_opencv.cc
  ${PROJECT_SOURCE_DIR}/apps/report/html_text.cc)
target_compile_options(flexid_fuzz_support PRIVATE -O0 -g0)
target_compile_definitions(flexid_fuzz_support PRIVATE FLEXID_BINDIR_TO_LIBDIR="../lib" FLEXID_INSTALL_LIBDIR="/usr/lib")
target_include_directories(flexid_fuzz_support PUBLIC
  ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/ancf/include ${PROJECT_SOURCE_DIR}/ancf/src ${PROJECT_SOURCE_DIR}/identify/include
  ${PROJECT_SOURCE_DIR}/tracker/include ${PROJECT_SOURCE_DIR}/tracker/src)
target_link_libraries(flexid_fuzz_support PUBLIC yaml-cpp nlohmann_json::nlohmann_json Eigen3::Eigen Ceres::ceres
                      opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs opencv_videoio LAPACK::LAPACK ${CMAKE_DL_LIBS})

# The readers: every byte of a user's file goes through these, instrumented.
add_library(flexid_fuzz_readers STATIC
  ${PROJECT_SOURCE_DIR}/apps/track_csv.cc
  ${PROJECT_SOURCE_DIR}/apps/edit_distance.cc
  ${PROJECT_SOURCE_DIR}/apps/yaml_section.cc
  ${PROJECT_SOURCE_DIR}/apps/experiment_yaml.cc
  ${PROJECT_SOURCE_DIR}/apps/beam_yaml.cc
  ${PROJECT_SOURCE_DIR}/apps/plate_yaml.cc
  ${PROJECT_SOURCE_DIR}/apps/fit_yaml.cc
  ${PROJECT_SOURCE_DIR}/apps/calibration_yaml.cc
  ${PROJECT_SOURCE_DIR}/apps/resource_limits.cc
  ${PROJECT_SOURCE_DIR}/apps/report/report_data.cc
  ${PROJECT_SOURCE_DIR}/apps/report/report_warnings.cc
  ${PROJECT_SOURCE_DIR}/apps/report/numeric_csv.cc
  ${PROJECT_SOURCE_DIR}/tracker/src/photron.cc
  ${PROJECT_SOURCE_DIR}/tracker/src/footage.cc)
target_compile_options(flexid_fuzz_readers PUBLIC ${FLEXID_SANITIZERS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(flexid_fuzz_readers PUBLIC -fsanitize=address,undefined)
target_link_libraries(flexid_fuzz_readers PUBLIC flexid_fuzz_support)

foreach(harness track_csv experiment_yaml calibration_yaml photron image_folder report_json)
  # footage_builtin.cc installs the codecs before main() (an image folder's images are decoded).
  add_executable(fuzz_${harness} fuzz_${harness}.cc ${PROJECT_SOURCE_DIR}/tracker/src/footage_builtin.cc)
  target_compile_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${harness} PRIVATE flexid_fuzz_readers)
endforeach()
