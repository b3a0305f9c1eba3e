amr_add_library(slam
  SOURCES src/ekf_slam.cpp src/association_scoring.cpp
  PUBLIC_DEPS amr::core amr::localization Eigen3::Eigen)
