flexid_test(test_identify SOURCES
  cantilever_frequency_test.cc
  material_test.cc
  LIBS flexid::identify)
flexid_test(test_fit SOURCES
  fit_test.cc
  fit_cli_test.cc
  LIBS flexid::identify nlohmann_json::nlohmann_json)
add_dependencies(test_fit flexid)
