amr_add_test(test_slam_ekf SOURCES test_ekf_slam.cpp DEPS amr::slam amr::io amr::eval)
amr_add_test(test_slam_app SOURCES test_app.cpp DEPS amr::io amr::core nlohmann_json::nlohmann_json
             APPS amr-slam amr-import)
amr_add_test(test_slam_victoria_park SOURCES test_victoria_park_gps.cpp DEPS amr::core nlohmann_json::nlohmann_json
             APPS amr-slam amr-import amr-eval)
