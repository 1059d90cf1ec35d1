flexid_test(test_ancf SOURCES
  beam_element_test.cc
  LIBS flexid::ancf)
flexid_test(test_ancf_plate SOURCES
  plate_element_test.cc
  plate_model_test.cc
  LIBS flexid::ancf Ceres::ceres)
