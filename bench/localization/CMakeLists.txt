# Localization benchmarks and helpers (MRPT peers): not part of the test suite.
find_package(mrpt-maps REQUIRED)
find_package(mrpt-obs REQUIRED)
add_executable(bench_localization_raycast bench_raycast.cpp)
target_link_libraries(bench_localization_raycast PRIVATE amr::localization amr::maps mrpt::maps mrpt::obs)
set_target_properties(bench_localization_raycast PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# simplemap -> gridmap with MRPT (for MRPT's localization_demo), written in our formats.
add_executable(amr-bench-simplemap2grid simplemap_to_grid.cpp)
target_link_libraries(amr-bench-simplemap2grid PRIVATE amr::maps mrpt::maps mrpt::obs)
set_target_properties(amr-bench-simplemap2grid PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Scans of a simulated rawlog replaced by MRPT's laserScanSimulator at the ground-truth poses.
add_executable(amr-bench-mrpt-resimulate mrpt_resimulate.cpp)
target_link_libraries(amr-bench-mrpt-resimulate PRIVATE amr::io amr::maps amr::core mrpt::maps mrpt::obs)
set_target_properties(amr-bench-mrpt-resimulate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# One correlative search: branch and bound against the exhaustive coarse lattice, on a rawlog's scans.
add_executable(bench_localization_correlative bench_correlative.cpp)
target_link_libraries(bench_localization_correlative PRIVATE amr::localization amr::io amr::maps)
set_target_properties(bench_localization_correlative PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
