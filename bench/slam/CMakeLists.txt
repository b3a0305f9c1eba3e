# SLAM benchmarks (MRPT's kf-slam is the peer): not part of the test suite.
add_executable(bench_slam_scaling bench_scaling.cpp)
target_link_libraries(bench_slam_scaling PRIVATE amr::slam amr::core)
set_target_properties(bench_slam_scaling PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
