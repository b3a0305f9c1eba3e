amr_add_test(test_slam_ekf SOURCES test_ekf_slam.cpp DEPS amr::slam amr::io amr::eval)
