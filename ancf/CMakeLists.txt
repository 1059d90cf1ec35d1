pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
flexid_library(ancf
  SOURCES
    src/banded_matrix.cc
    src/beam_element.cc
    src/cantilever.cc
    src/cantilever_model.cc
    src/experiments.cc
    src/generalized_alpha.cc
    src/modal.cc
    src/plate.cc
    src/plate_element.cc
    src/plate_element_forces.cc
    src/plate_element_split.cc
    src/plate_model.cc
    src/plate_residual.cc
    src/plate_solver.cc
    src/simulate_beam.cc
    src/simulate_plate.cc
    src/statics.cc
  PUBLIC_DEPENDS Eigen3::Eigen
  # Ceres only for its header-only ceres::Jet, the scalar the explicit instantiations are compiled for.
  PRIVATE_DEPENDS PkgConfig::LAPACKE ${LAPACK_LIBRARIES} Ceres::ceres)
