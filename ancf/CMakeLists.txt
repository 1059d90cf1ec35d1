pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
flexid_library(ancf
  SOURCES
    src/banded_matrix.cc
    src/cantilever.cc
    src/cantilever_model.cc
    src/experiment.cc
    src/generalized_alpha.cc
    src/modal.cc
    src/plate_experiment.cc
    src/plate_modal.cc
    src/plate_model.cc
    src/statics.cc
  PUBLIC_DEPENDS Eigen3::Eigen
  PRIVATE_DEPENDS PkgConfig::LAPACKE ${LAPACK_LIBRARIES})
