flexid_library(identify
  SOURCES
    src/cantilever_frequency.cc
    src/material.cc
    src/fit.cc
  PUBLIC_DEPENDS flexid::ancf Eigen3::Eigen Ceres::ceres PkgConfig::FFTW3)
