amr_add_test(test_humanoid_preview SOURCES test_preview.cpp DEPS amr::humanoid)
amr_add_test(test_humanoid_footsteps SOURCES test_footsteps.cpp DEPS amr::humanoid)
amr_add_test(test_humanoid_qp SOURCES test_qp.cpp DEPS amr::humanoid)
amr_add_test(test_humanoid_ismpc SOURCES test_ismpc.cpp DEPS amr::humanoid)
