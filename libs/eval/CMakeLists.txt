find_package(Boost REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
amr_add_library(eval
  SOURCES src/trajectory_metrics.cpp src/umeyama_alignment.cpp src/landmark_metrics.cpp
          src/trajectory_plot.cpp
  PUBLIC_DEPS amr::core amr::io
  PRIVATE_DEPS Boost::boost opencv_core opencv_imgproc opencv_imgcodecs)
