# chart_assets.cmake without npm: it must still write a source, with empty scripts and licences and
# the reason, and never reach the network (an npm that does not exist cannot).
#   cmake -DSCRIPT=<chart_assets.cmake> -DWORK=<scratch dir> -P report_chart_assets_test.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

# case: NPM value; expected reason (a substring of the generated problem text)
set(cases
  "|npm was not found when flexid was built"
  "${WORK}/no-such-dir/npm|npm pack vega@6.2.0 failed when flexid was built")
set(i 0)
foreach(c IN LISTS cases)
  string(FIND "${c}" "|" bar)
  string(SUBSTRING "${c}" 0 ${bar} npm)
  math(EXPR from "${bar} + 1")
  string(SUBSTRING "${c}" ${from} -1 reason)
  set(out "${WORK}/case${i}/chart_assets.cc")
  execute_process(COMMAND "${CMAKE_COMMAND}" "-DNPM=${npm}" "-DOUT=${out}" "-DWORK=${WORK}/case${i}/npm"
                          -P "${SCRIPT}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "NPM='${npm}': chart_assets.cmake failed (${rc}): ${log}")
  endif()
  if(NOT EXISTS "${out}")
    message(FATAL_ERROR "NPM='${npm}': no ${out}")
  endif()
  file(READ "${out}" src)
  foreach(want
      "const char* const kScript[] = {\n    nullptr};"
      "const char* const kLicence[] = {\n    nullptr};"
      "return {join(kScript), join(kLicence), \"\", \"${reason}")
    string(FIND "${src}" "${want}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "NPM='${npm}': the generated source lacks\n${want}\n--- it reads:\n${src}")
    endif()
  endforeach()
  string(FIND "${src}" "R\"flexid_js(" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "NPM='${npm}': the generated source holds a script")
  endif()
  file(GLOB tarballs "${WORK}/case${i}/npm/*.tgz")
  if(tarballs)
    message(FATAL_ERROR "NPM='${npm}': tarballs appeared: ${tarballs}")
  endif()
  message(STATUS "NPM='${npm}': empty library, reason '${reason}'")
  math(EXPR i "${i} + 1")
endforeach()
