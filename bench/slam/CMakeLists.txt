# SLAM benchmarks (MRPT's kf-slam is the peer): not part of the test suite.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(bench_slam_scaling bench_scaling.cpp)
target_link_libraries(bench_slam_scaling PRIVATE amr::slam amr::core opencv_core opencv_imgproc opencv_imgcodecs)
set_target_properties(bench_slam_scaling PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
