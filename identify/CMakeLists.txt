flexid_library(identify
  SOURCES
    src/cantilever_frequency.cc
    src/material.cc
    src/signal.cc
    src/spectrum.cc
    src/damped_sinusoids.cc
    src/damped_sinusoids_start.cc
    src/log_decrement.cc
    src/youngs_modulus.cc
    src/modal_identification.cc
    src/fit.cc
    src/fit_plate.cc
    src/plate_modulus.cc
  PUBLIC_DEPENDS flexid::ancf Eigen3::Eigen Ceres::ceres PkgConfig::FFTW3)
