find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(mrpt-maps REQUIRED)
amr_add_library(maps
  SOURCES src/occupancy_grid.cpp src/map_io.cpp src/mrpt_gridmap.cpp src/distance_transform.cpp
          src/map_canvas.cpp src/ray_casting.cpp
  PUBLIC_DEPS amr::core opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs yaml-cpp mrpt::maps)
