cmake_minimum_required(VERSION 3.25)
project(flexid VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "High-speed footage of flexible structures to validated material and damping parameters")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLEXID_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FLEXID_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FLEXID_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLEXID_FUZZ "Build only the libFuzzer harnesses of tests/fuzz (clang; scripts/fuzz.sh)" OFF)
# FLEXID_PYTHON (the Python module): see python/CMakeLists.txt; ON when pybind11 and NumPy are found.

include(GNUInstallDirs)
include(cmake/FlexidOptions.cmake)

# Dependencies: every one a Debian 12 package (scripts/setup.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(LAPACK REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)

if(FLEXID_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(ancf)
add_subdirectory(identify)
add_subdirectory(tracker)
add_subdirectory(apps)
add_subdirectory(python)  # `import flexid` (docs/python.md); off under FLEXID_SANITIZE

if(FLEXID_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# find_package(flexid) after `cmake --install`.
include(CMakePackageConfigHelpers)
install(EXPORT flexidTargets NAMESPACE flexid:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexid)
configure_package_config_file(cmake/flexidConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flexidConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexid)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flexidConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexidConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/flexidConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexid)

# The sample footage, for `flexid demo` from an installed binary.
install(DIRECTORY videos/ DESTINATION ${CMAKE_INSTALL_DATADIR}/flexid/videos)
