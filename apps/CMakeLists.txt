# The verbs' code as an internal library (tests/apps link it), and the thin flexid executable.
add_library(flexid_cli STATIC
  atomic_file.cc
  experiment_yaml.cc
  track_csv.cc
  verb_simulate.cc
  verb_synth.cc
  yaml_section.cc)
target_include_directories(flexid_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flexid_cli PUBLIC flexid::ancf flexid::identify flexid::tracker yaml-cpp
                      nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE flexid_options)

add_executable(flexid main.cc)
target_link_libraries(flexid PRIVATE flexid_cli flexid_options)
install(TARGETS flexid RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
