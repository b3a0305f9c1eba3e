amr_add_app(amr-plan SOURCES main.cpp DEPS amr::planning amr::maps amr::core CLI11::CLI11)
