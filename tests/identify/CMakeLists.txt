flexid_test(test_identify SOURCES
  cantilever_frequency_test.cc
  material_test.cc
  modal_identification_test.cc
  log_decrement_test.cc
  youngs_modulus_test.cc
  ancf_modulus_test.cc
  identify_cli_test.cc
  spectrum_test.cc
  free_decays_test.cc
  robust_covariance_test.cc
  identify_budget_test.cc
  finer_mesh_test.cc
  LIBS flexid::identify)
target_link_libraries(test_identify PRIVATE nlohmann_json::nlohmann_json)
flexid_test(test_fit SOURCES
  fit_test.cc
  fit_estimates_test.cc
  fit_verdict_test.cc
  fit_cli_test.cc
  fit_plate_test.cc
  fit_plate_cli_test.cc
  fit_uncertainty_test.cc
  LIBS flexid::identify nlohmann_json::nlohmann_json)
add_dependencies(test_fit flexid)
