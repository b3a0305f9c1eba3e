find_package(Boost REQUIRED)
configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
amr_add_library(core
  SOURCES src/error.cpp src/atomic_file.cpp src/sha256.cpp src/run_log.cpp src/tum.cpp
          src/progress.cpp src/csv.cpp src/app.cpp src/consistency.cpp src/interrupt.cpp src/covariance_guard.cpp
          src/allocation_limit.cpp src/landmarks_csv.cpp src/time_matching.cpp src/plot.cpp src/huge_pages.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  PUBLIC_DEPS Eigen3::Eigen nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE_DEPS Boost::boost)
# The plotting layer (matplotlib, plot.hpp): found beside the installed binary (share/amr) or in the source tree.
target_compile_definitions(amr_core PRIVATE AMR_CORE_PYTHON_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python")
install(PROGRAMS python/amr_plots.py DESTINATION ${CMAKE_INSTALL_DATADIR}/amr)
