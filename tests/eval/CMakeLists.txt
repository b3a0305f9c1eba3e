amr_add_test(test_eval_metrics SOURCES test_metrics.cpp DEPS amr::eval amr::io amr::core APPS amr-eval amr-localize)
add_dependencies(test_eval_metrics amr-eval amr-localize)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
amr_add_test(test_eval_batch SOURCES test_batch.cpp DEPS amr::eval amr::core opencv_core opencv_imgcodecs
             APPS amr-eval amr-localize amr-plan amr-simulate amr-slam amr-gait amr-import)
add_dependencies(test_eval_batch amr-eval amr-localize amr-plan amr-simulate amr-map amr-slam amr-gait amr-import)
