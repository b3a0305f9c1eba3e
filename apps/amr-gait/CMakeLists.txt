amr_add_app(amr-gait SOURCES main.cpp DEPS amr::humanoid amr::maps amr::core CLI11::CLI11)
