amr_add_test(test_core SOURCES test_core.cpp DEPS amr::core)
amr_add_test(test_core_consistency SOURCES test_consistency.cpp DEPS amr::core)
amr_add_test(test_core_csv SOURCES test_csv.cpp DEPS amr::core)
