file(REMOVE_RECURSE ${PREFIX} ${WORK})
foreach(step
    "${CMAKE_COMMAND};--install;${BINARY_DIR};--prefix;${PREFIX}"
    "${CMAKE_COMMAND};-S;${CONSUMER};-B;${WORK};-DCMAKE_PREFIX_PATH=${PREFIX};-DCMAKE_BUILD_TYPE=Release"
    "${CMAKE_COMMAND};--build;${WORK}"
    "${WORK}/consumer")
  execute_process(COMMAND ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step failed (${rc}): ${step}\n${out}\n${err}")
  endif()
endforeach()
message(STATUS "consumer: ${out}")
