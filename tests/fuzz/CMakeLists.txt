# Fuzz targets: the parsers (fuzz_targets.cpp, compiled once) and one small binary per parser
# (fuzz_entry.cpp). With -DAMR_FUZZ=ON and clang they are libFuzzer binaries (scripts/sanitizers runs them
# for a bounded time); otherwise each is linked with a replay main. Either way ctest runs each over its kept
# regression inputs (tests/fuzz/regressions/<target>/), so a crash once found stays fixed in every build.
set(AMR_FUZZ_TARGETS rawlog map_image ros_yaml gridmap movingai_map movingai_scen polygons carmen mrclam
    victoria_park mat_file tum landmarks_csv csv plan_json footsteps run_json ini pcd octomap)
add_library(amr_fuzz_parsers STATIC fuzz_targets.cpp)
target_link_libraries(amr_fuzz_parsers PUBLIC amr::io amr::maps amr::maps3d amr::planning amr::humanoid amr::eval amr::core)
foreach(t ${AMR_FUZZ_TARGETS})
  set(name fuzz_${t})
  if(AMR_FUZZ)
    add_executable(${name} fuzz_entry.cpp)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    add_test(NAME ${name}_regressions COMMAND ${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  else()
    add_executable(${name} fuzz_entry.cpp replay_main.cpp)
    add_test(NAME ${name}_regressions COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    set_tests_properties(${name}_regressions PROPERTIES PASS_REGULAR_EXPRESSION "replayed [0-9]+ inputs")
  endif()
  target_compile_definitions(${name} PRIVATE AMR_FUZZ_TARGET="${t}")
  target_link_libraries(${name} PRIVATE amr_fuzz_parsers)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
