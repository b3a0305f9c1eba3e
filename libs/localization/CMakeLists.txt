amr_add_library(localization
  SOURCES src/unicycle.cpp src/scan_model.cpp src/ekf_localization.cpp
          src/landmark_model.cpp src/data_association.cpp src/localization_run.cpp src/likelihood_field.cpp src/correlative_search.cpp
          src/odometry_calibration.cpp src/split_covariance_intersection.cpp
  PUBLIC_DEPS amr::core amr::maps amr::io Eigen3::Eigen)
