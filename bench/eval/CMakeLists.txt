# Peers of the amr apps as one-run commands for amr-eval batch manifests (bench/manifests/): each writes
# OUT/metrics.json with the metric names of the amr app it is compared with. Built into build/bench/.
find_package(mrpt-nav QUIET)
find_package(OpenCV QUIET COMPONENTS core imgproc ximgproc)
if(mrpt-nav_FOUND)
  add_executable(peer-mrpt-planner mrpt_planner.cpp)
  target_link_libraries(peer-mrpt-planner PRIVATE amr::maps amr::core mrpt::nav)
  set_target_properties(peer-mrpt-planner PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endif()
if(OpenCV_FOUND)
  add_executable(peer-skeleton skeleton.cpp)
  target_link_libraries(peer-skeleton PRIVATE amr::planning amr::maps amr::core opencv_ximgproc opencv_imgproc)
  set_target_properties(peer-skeleton PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endif()
