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

# The installed binary finds its footage module in the libdir beside its bindir.
execute_process(COMMAND ${PREFIX}/bin/flexid track ${PREFIX}/share/flexid/videos/small_release/small_release.avi
                        -o ${WORK}/track.csv --no-progress
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/track.csv)
  message(FATAL_ERROR "the installed flexid track failed (${rc}): ${err}")
endif()
