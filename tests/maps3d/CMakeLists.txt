find_package(octomap REQUIRED)
amr_add_test(test_maps3d SOURCES test_cloud_io.cpp DEPS amr::maps3d ${OCTOMAP_LIBRARIES})
target_include_directories(test_maps3d SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
