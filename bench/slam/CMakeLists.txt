# SLAM benchmarks (MRPT's kf-slam is the peer): not part of the test suite.
add_executable(bench_slam_scaling bench_scaling.cpp)
target_link_libraries(bench_slam_scaling PRIVATE amr::slam amr::core)
set_target_properties(bench_slam_scaling PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# MRPT's CRangeBearingKFSLAM2D (kf-slam's filter) timed per step like amr-slam's step_ms.
find_package(mrpt-slam REQUIRED)
add_executable(bench_slam_kfslam bench_kfslam.cpp)
target_link_libraries(bench_slam_kfslam PRIVATE amr::eval amr::core mrpt::slam)
set_target_properties(bench_slam_kfslam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
