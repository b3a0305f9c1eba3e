amr_add_app(amr-import SOURCES main.cpp DEPS amr::io amr::maps amr::core)
