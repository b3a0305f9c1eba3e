amr_add_app(bench_humanoid_ismpc SOURCES bench_ismpc.cpp DEPS amr::humanoid)
set_target_properties(bench_humanoid_ismpc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
