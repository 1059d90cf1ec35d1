# pytest over the Python module (Debian's python3-pytest), one ctest test per file. Each test runs the
# built flexid binary on the same inputs and compares its files with what the module returns.
get_property(module_dir GLOBAL PROPERTY FLEXID_PYTHON_MODULE_DIR)
file(GLOB test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${test_files})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME Python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest ${file} -q -p no:cacheprovider
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(Python.${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${module_dir};FLEXID_BINARY=$<TARGET_FILE:flexid>;FLEXID_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
endforeach()
