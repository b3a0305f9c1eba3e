find_package(mrpt-obs REQUIRED)
find_package(ZLIB REQUIRED)
amr_add_test(test_io_rawlog SOURCES test_rawlog.cpp DEPS amr::io amr::maps amr::core ZLIB::ZLIB)
amr_add_test(test_io_simulator SOURCES test_simulator.cpp DEPS amr::io amr::maps amr::core APPS amr-simulate)
amr_add_test(test_io_importers SOURCES test_importers.cpp DEPS amr::io amr::maps amr::core mrpt::obs
             APPS amr-import amr-map)
add_dependencies(test_io_importers amr-map amr-import)
add_dependencies(test_io_simulator amr-simulate)
amr_add_test(test_io_mat_file SOURCES test_mat_file.cpp DEPS amr::io amr::core ZLIB::ZLIB)
