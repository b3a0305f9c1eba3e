find_package(Boost REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
amr_add_library(eval
  SOURCES src/trajectory_metrics.cpp src/umeyama_alignment.cpp src/landmark_metrics.cpp
          src/trajectory_plot.cpp src/manifest.cpp src/batch_runner.cpp src/report.cpp src/plot_layer.cpp
  PUBLIC_DEPS amr::core amr::io
  PRIVATE_DEPS Boost::boost opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp)
# The plotting layer (matplotlib): found beside the installed binary (share/amr) or in the source tree.
target_compile_definitions(amr_eval PRIVATE AMR_EVAL_PYTHON_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python")
install(PROGRAMS python/amr_plots.py DESTINATION ${CMAKE_INSTALL_DATADIR}/amr)
