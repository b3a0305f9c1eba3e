amr_add_app(amr-simulate SOURCES main.cpp DEPS amr::io amr::maps amr::core)
