find_package(Boost REQUIRED)
amr_add_library(planning
  SOURCES src/cspace.cpp src/astar.cpp src/movingai.cpp src/retraction.cpp src/exact_voronoi.cpp
          src/portal_search.cpp src/funnel.cpp src/quadtree.cpp src/trapezoidal_decomposition.cpp src/polygon_world.cpp
          src/planner_factory.cpp src/plan_output.cpp src/prm.cpp src/rrt.cpp src/rrt_unicycle.cpp src/shortcut.cpp src/bspline.cpp src/potential_field.cpp
          src/benchmark.cpp
  PUBLIC_DEPS amr::maps nlohmann_json::nlohmann_json
  PRIVATE_DEPS Boost::boost opencv_imgproc)
