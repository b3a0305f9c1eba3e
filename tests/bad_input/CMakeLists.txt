amr_add_test(test_bad_input SOURCES test_bad_input.cpp DEPS nlohmann_json::nlohmann_json
             APPS amr-map amr-simulate amr-import amr-localize amr-plan amr-eval amr-slam amr-gait)
amr_add_test(test_interrupt SOURCES test_interrupt.cpp DEPS nlohmann_json::nlohmann_json APPS amr-localize)
