# Speed of the io module against MRPT doing the same job (a small main printing a table).
find_package(mrpt-maps REQUIRED)
add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE amr::io amr::maps amr::core mrpt::maps)
target_compile_definitions(bench_io PRIVATE AMR_SOURCE_DIR="${AMR_SHARE_DIR}" AMR_SHARED_DATASETS="${AMR_SHARED_DATASETS}")
set_target_properties(bench_io PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
