find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
amr_add_library(humanoid
  SOURCES src/footstep_plan.cpp src/footstep_planner.cpp src/preview_control.cpp src/ismpc.cpp
          src/goldfarb_idnani.cpp src/gait.cpp src/gait_output.cpp
  PUBLIC_DEPS amr::maps Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS amr::io opencv_imgproc opencv_imgcodecs)
