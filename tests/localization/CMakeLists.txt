amr_add_test(test_localization_unicycle SOURCES test_unicycle.cpp DEPS amr::localization)
amr_add_test(test_localization_ray_casting SOURCES test_ray_casting.cpp DEPS amr::localization)
amr_add_test(test_localization_ekf SOURCES test_ekf.cpp DEPS amr::localization)
amr_add_test(test_localization_split_covariance_intersection SOURCES test_split_covariance_intersection.cpp
             DEPS amr::localization)
amr_add_test(test_localization_landmarks SOURCES test_landmarks.cpp DEPS amr::localization)
amr_add_test(test_localization_odometry_calibration SOURCES test_odometry_calibration.cpp DEPS amr::localization)
amr_add_test(test_localization_app SOURCES test_app.cpp DEPS amr::localization amr::maps amr::core
             APPS amr-localize amr-simulate)
amr_add_test(test_localization_real SOURCES test_real.cpp DEPS amr::localization amr::io amr::maps amr::core)
amr_add_test(test_localization_time_matching SOURCES test_time_matching.cpp DEPS amr::io amr::eval amr::core)
amr_add_test(test_localization_mrpt_simulation SOURCES test_mrpt_simulation.cpp
             DEPS amr::localization amr::io amr::maps amr::core nlohmann_json::nlohmann_json APPS amr-localize)
amr_add_test(test_localization_correlative SOURCES test_correlative.cpp DEPS amr::localization amr::io)
