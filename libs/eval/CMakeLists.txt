find_package(Boost REQUIRED)
find_package(yaml-cpp REQUIRED)
amr_add_library(eval
  SOURCES src/trajectory_metrics.cpp src/umeyama_alignment.cpp src/landmark_metrics.cpp src/ospa.cpp
          src/trajectory_plot.cpp src/manifest.cpp src/batch_runner.cpp src/report.cpp
  PUBLIC_DEPS amr::core amr::io
  PRIVATE_DEPS Boost::boost yaml-cpp)
