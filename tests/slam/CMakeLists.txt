amr_add_test(test_slam_ekf SOURCES test_ekf_slam.cpp DEPS amr::slam amr::io amr::eval)
amr_add_test(test_slam_app SOURCES test_app.cpp DEPS amr::io amr::core nlohmann_json::nlohmann_json
             APPS amr-slam amr-import)
