include(GoogleTest)

# flexid_test(<name> SOURCES ... LIBS ...): a GoogleTest program, its cases registered with ctest.
function(flexid_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main flexid_options)
  target_compile_definitions(${name} PRIVATE FLEXID_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             FLEXID_BINARY="$<TARGET_FILE:flexid>")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(ancf)
add_subdirectory(identify)
add_subdirectory(tracker)
add_subdirectory(apps)
if(NOT FLEXID_SANITIZE)
  add_subdirectory(install)  # the sanitizer flags are not part of the installed package
endif()
if(TARGET flexid_python)
  add_subdirectory(python)  # pytest over the Python module
endif()
if(FLEXID_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The code limits outside tests/ (no function over 120 lines, no source file over 600 lines), by
# Universal Ctags: scripts/check_code_limits.py.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME CodeLimits COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_code_limits.py ${PROJECT_SOURCE_DIR})
