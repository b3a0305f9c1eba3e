cmake_minimum_required(VERSION 3.25)
# C is required by PCL's CMake config (VTK's MPI lookup fails without it).
project(amr VERSION 0.1.0 DESCRIPTION "Autonomous mobile robotics toolkit on MRPT" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AMR_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(AMR_BUILD_TESTS "Build the test suite" ON)
option(AMR_BUILD_BENCH "Build the benchmarks" ON)
option(AMR_FUZZ "Build tests/fuzz as libFuzzer targets (clang; use with AMR_SANITIZE, see scripts/sanitizers)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_compile_options(-Wall -Wextra -Wpedantic)
if(AMR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AMR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AMR_FUZZ needs clang (cmake -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

set(AMR_SHARE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
set(AMR_SHARED_DATASETS "${CMAKE_CURRENT_SOURCE_DIR}/../shared/datasets" CACHE PATH
    "Folder of the public datasets (tests skip when absent)")

# amr_add_library(<module> SOURCES ... DEPS ...): libs/<module> -> target amr_<module>, alias amr::<module>.
function(amr_add_library module)
  cmake_parse_arguments(A "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(amr_${module} ${A_SOURCES})
  add_library(amr::${module} ALIAS amr_${module})
  set_target_properties(amr_${module} PROPERTIES EXPORT_NAME ${module} OUTPUT_NAME amr_${module}
                        POSITION_INDEPENDENT_CODE ON)
  target_include_directories(amr_${module} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(amr_${module} PUBLIC ${A_PUBLIC_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  install(TARGETS amr_${module} EXPORT amrTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# amr_add_app(<name> SOURCES ... DEPS ...): a thin main over the libraries.
function(amr_add_app name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

# Layers go one way: core -> io/maps -> localization/slam/planning/humanoid -> eval -> apps.
set(AMR_MODULES core maps maps3d io localization slam planning humanoid eval)
foreach(m ${AMR_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/libs/${m}/CMakeLists.txt)
    add_subdirectory(libs/${m})
  endif()
endforeach()

file(GLOB AMR_APP_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/apps/*)
foreach(d ${AMR_APP_DIRS})
  if(EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()

if(AMR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # amr_add_test(<name> SOURCES ... DEPS ... [APPS app...]): one gtest binary, tests discovered by ctest.
  # APPS: the apps the tests run (built before the test binary, so such a test never skips for a missing app).
  # A GTEST_SKIP is reported by ctest as skipped, not passed.
  function(amr_add_test name)
    cmake_parse_arguments(A "" "" "SOURCES;DEPS;APPS" ${ARGN})
    add_executable(${name} ${A_SOURCES})
    target_link_libraries(${name} PRIVATE ${A_DEPS} GTest::gtest_main)
    if(A_APPS)
      add_dependencies(${name} ${A_APPS})
    endif()
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/tests/common)
    target_compile_definitions(${name} PRIVATE
      AMR_SOURCE_DIR="${AMR_SHARE_DIR}" AMR_SHARED_DATASETS="${AMR_SHARED_DATASETS}"
      AMR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 900 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  endfunction()
  foreach(m ${AMR_MODULES} apps bad_input fuzz)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${m}/CMakeLists.txt)
      add_subdirectory(tests/${m})
    endif()
  endforeach()
endif()

if(AMR_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# find_package(amr) support.
configure_package_config_file(cmake/amrConfig.cmake.in ${CMAKE_BINARY_DIR}/amrConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/amr)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/amrConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(EXPORT amrTargets NAMESPACE amr:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/amr)
install(FILES ${CMAKE_BINARY_DIR}/amrConfig.cmake ${CMAKE_BINARY_DIR}/amrConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/amr)
