amr_add_test(test_planning_astar SOURCES test_astar.cpp DEPS amr::planning amr::maps)
amr_add_test(test_planning_planners SOURCES test_planners.cpp DEPS amr::planning amr::maps)
amr_add_test(test_planning_decomposition SOURCES test_decomposition.cpp DEPS amr::planning amr::maps)
amr_add_test(test_planning_gvd SOURCES test_gvd.cpp DEPS amr::planning amr::maps)
amr_add_test(test_planning_app SOURCES test_app.cpp DEPS amr::planning amr::maps opencv_imgcodecs nlohmann_json::nlohmann_json
             APPS amr-plan)
amr_add_test(test_planning_sampling SOURCES test_sampling.cpp DEPS amr::planning amr::maps)
amr_add_test(test_planning_unicycle SOURCES test_unicycle.cpp DEPS amr::planning amr::maps)
amr_add_test(test_planning_potential SOURCES test_potential.cpp DEPS amr::planning amr::maps)
