amr_add_test(test_eval_metrics SOURCES test_metrics.cpp DEPS amr::eval amr::io amr::core)
add_dependencies(test_eval_metrics amr-eval amr-localize)
