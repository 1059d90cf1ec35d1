# Warnings and sanitizers, applied to flexid's own targets through flexid_options().
add_library(flexid_options INTERFACE)
target_compile_options(flexid_options INTERFACE -Wall -Wextra -Wpedantic)
if(FLEXID_SANITIZE)
  target_compile_options(flexid_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
    # Eigen 3.4's SparseMatrix copy constructor reads its never-initialised m_isRValue flag
    # (SparseMatrixBase.h:194, "load of value 250, which is not a valid value for type 'bool'"): an
    # Eigen defect in header code, so UBSan's bool check is off; every other check stays fatal.
    -fno-sanitize=bool)
  target_link_options(flexid_options INTERFACE -fsanitize=address,undefined)
endif()

# flexid_library(NAME <name> SOURCES ... DEPENDS ...): the library target flexid_<name>,
# alias flexid::<name>, public headers in <name>/include, installed and exported.
function(flexid_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(flexid_${name} ${ARG_SOURCES})
  add_library(flexid::${name} ALIAS flexid_${name})
  set_target_properties(flexid_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME flexid_${name}
                        POSITION_INDEPENDENT_CODE ON)
  target_include_directories(flexid_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(flexid_${name} PUBLIC ${ARG_PUBLIC_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS}
                        $<BUILD_INTERFACE:flexid_options>)
  install(TARGETS flexid_${name} EXPORT flexidTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
