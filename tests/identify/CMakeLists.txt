flexid_test(test_identify SOURCES
  cantilever_frequency_test.cc
  material_test.cc
  modal_identification_test.cc
  LIBS flexid::identify)
