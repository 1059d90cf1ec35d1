# find_package(flexid) works after `cmake --install`: install into a scratch prefix, build and run
# a consumer project against it; the installed flexid tracks a bundled clip (its footage module found).
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
add_test(NAME Install.FindPackageConsumer
  COMMAND ${CMAKE_COMMAND}
    -DBINARY_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${prefix}
    -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer-build
    -DBUILD_TYPE=$<CONFIG>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(Install.FindPackageConsumer PROPERTIES TIMEOUT 300)
