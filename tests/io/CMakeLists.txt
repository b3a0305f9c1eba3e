amr_add_test(test_io_rawlog SOURCES test_rawlog.cpp DEPS amr::io amr::maps amr::core)
amr_add_test(test_io_simulator SOURCES test_simulator.cpp DEPS amr::io amr::maps amr::core)
