find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
amr_add_library(humanoid
  SOURCES src/footstep_plan.cpp src/footstep_planner.cpp src/preview_control.cpp src/ismpc.cpp
          src/goldfarb_idnani.cpp src/gait.cpp src/gait_output.cpp
          src/closed_loop_ik.cpp
  PUBLIC_DEPS amr::maps Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS amr::io opencv_imgproc opencv_imgcodecs ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
target_include_directories(amr_humanoid PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
