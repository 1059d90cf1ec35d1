# The Python module `flexid` (docs/python.md): thin pybind11 bindings over the verbs' library calls
# (flexid_cli). FLEXID_PYTHON defaults to ON when pybind11 and Python 3 with NumPy are found, and to
# OFF under FLEXID_SANITIZE (an ASan-built module cannot be loaded into an unsanitized python).

# Debian's interpreter (python3 on PATH may be another one, e.g. a pyenv shim without NumPy).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python 3 interpreter the module is built for and tested with")
endif()

if(FLEXID_SANITIZE)
  message(STATUS "flexid: Python module off under FLEXID_SANITIZE (an ASan-built module cannot be loaded into python)")
  set(FLEXID_PYTHON OFF CACHE BOOL "Build the Python module (python/)")
  return()
endif()

find_package(Python3 3.7 QUIET COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(_flexid_python_found OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(_flexid_python_found ON)
endif()
option(FLEXID_PYTHON "Build the Python module (python/; needs pybind11-dev, python3-dev, python3-numpy)" ${_flexid_python_found})
if(NOT _flexid_python_found)
  # Said even when FLEXID_PYTHON is ON: the module needs them (-DFLEXID_PYTHON=ON again after installing them).
  message(STATUS "flexid: Python module off: pybind11 (pybind11-dev) or Python 3 with NumPy "
                 "(python3-dev, python3-numpy) not found for ${Python3_EXECUTABLE}")
  return()
endif()
if(NOT FLEXID_PYTHON)
  message(STATUS "flexid: Python module off (FLEXID_PYTHON=OFF)")
  return()
endif()
message(STATUS "flexid: Python module on (${Python3_EXECUTABLE}, Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")

# The module links the verbs' static library into a shared object.
set_target_properties(flexid_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(flexid_python MODULE NO_EXTRAS
  src/module.cc
  src/convert.cc
  src/inputs.cc
  src/calls.cc)
set_target_properties(flexid_python PROPERTIES OUTPUT_NAME flexid CXX_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
# The codecs linked in (python's own start-up is not flexid's to save; the footage module is looked
# for next to the executable, which is python here).
set_target_properties(flexid_footage_builtin PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(flexid_python PRIVATE flexid_cli flexid_footage_builtin flexid_options)
target_compile_definitions(flexid_python PRIVATE FLEXID_VERSION="${PROJECT_VERSION}")
set_property(GLOBAL PROPERTY FLEXID_PYTHON_MODULE_DIR ${PROJECT_BINARY_DIR}/python)

# Where Debian's python3 finds it: /usr/local/lib/python3.X/dist-packages for the prefix /usr/local,
# PREFIX/lib/python3/dist-packages otherwise (/usr: Debian's own; another prefix needs PYTHONPATH).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr/local")
  set(_flexid_python_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
else()
  set(_flexid_python_dir lib/python3/dist-packages)
endif()
set(FLEXID_PYTHON_INSTALL_DIR ${_flexid_python_dir} CACHE STRING
    "Where `cmake --install` puts the Python module (relative: under CMAKE_INSTALL_PREFIX)")
install(TARGETS flexid_python LIBRARY DESTINATION ${FLEXID_PYTHON_INSTALL_DIR})
