find_package(octomap REQUIRED)
find_package(PCL REQUIRED COMPONENTS common io filters)
amr_add_library(maps3d
  SOURCES src/octomap_io.cpp src/pcd_io.cpp
  PUBLIC_DEPS amr::maps
  PRIVATE_DEPS ${OCTOMAP_LIBRARIES} ${PCL_LIBRARIES})
target_include_directories(amr_maps3d SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_compile_definitions(amr_maps3d PRIVATE ${PCL_DEFINITIONS})
