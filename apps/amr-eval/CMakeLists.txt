amr_add_app(amr-eval SOURCES main.cpp DEPS amr::eval amr::io amr::core)
