# Benchmarks (speed goals live here, not in tests): bench/<module>/CMakeLists.txt each.
find_package(benchmark QUIET)
foreach(m ${AMR_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()
