find_package(mrpt-obs REQUIRED)
find_package(mrpt-maps REQUIRED)
find_package(ZLIB REQUIRED)
amr_add_library(io
  SOURCES src/rawlog_reader.cpp src/rawlog_writer.cpp src/tour_generator.cpp
          src/simulator.cpp src/text_lines.cpp src/carmen_import.cpp src/mrclam_import.cpp
          src/victoria_park_import.cpp src/occupancy_mapping.cpp src/mat_file.cpp src/arc_length_timing.cpp src/mrpt_scan_simulation.cpp src/planarity.cpp
  PUBLIC_DEPS amr::core amr::maps
  PRIVATE_DEPS mrpt::obs mrpt::maps ZLIB::ZLIB)
