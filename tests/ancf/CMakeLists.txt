flexid_test(test_ancf SOURCES
  beam_element_test.cc
  reference_test.cc
  dynamics_test.cc
  tip_body_test.cc
  runs_test.cc
  split_steps_test.cc
  structure_test.cc
  banded_matrix_test.cc
  LIBS flexid::ancf flexid::identify Ceres::ceres)
flexid_test(test_ancf_plate SOURCES
  plate_element_test.cc
  plate_model_test.cc
  plate_solver_test.cc
  LIBS flexid::ancf Ceres::ceres)
