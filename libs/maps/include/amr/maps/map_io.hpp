#pragma once
// Reading and writing occupancy grids. Format by file name:
//   .png .pgm .bmp .jpg .jpeg  image (row 0 = top); writing one also writes a sibling ROS .yaml
//   .yaml .yml                 ROS map_server YAML + image, with nav2's semantics (trinary/scale/raw)
//   .gridmap .gridmap.gz       MRPT COccupancyGridMap2D (serialized, optionally gzipped)
//   .map                       Moving AI grid ('.' 'G' 'S' passable, '@' 'T' 'W' blocked, 'O' unknown)
// Errors throw amr::BadInput with the file name and the problem.
#include <filesystem>
#include <optional>
#include <string>

#include "amr/maps/occupancy_grid.hpp"

namespace amr::maps {

enum class MapFormat { Image, RosYaml, MrptGridmap, MovingAi, Unknown };

/// The format a path names (by its extension).
MapFormat mapFormatOf(const std::filesystem::path& file);

/// Options for inputs that do not carry their own geometry or thresholds (plain images, .map).
struct MapLoadOptions {
  std::optional<double> resolution;  ///< default: 0.05 m for images, 1 for Moving AI maps
  std::optional<Pose2> origin;       ///< default: lower-left corner at (0, 0)
  double occupiedThresh = 0.65;      ///< image: occupancy p = (255 - v) / 255 above this -> occupied
  double freeThresh = 0.196;         ///< image: p below this -> free, between -> unknown
  bool negate = false;
};

/// The ROS map_server YAML fields (nav2 semantics).
struct RosMapMeta {
  std::string image;
  double resolution = 0;
  Pose2 origin;
  bool negate = false;
  double occupiedThresh = 0.65;
  double freeThresh = 0.196;
  std::string mode = "trinary";  ///< trinary | scale | raw
};

/// Loads any supported map.
OccupancyGrid loadMap(const std::filesystem::path& file, const MapLoadOptions& opt = {});

/// Saves by extension (see above); writes atomically. Image outputs get a sibling YAML.
void saveMap(const OccupancyGrid& grid, const std::filesystem::path& file);

// Individual formats.
RosMapMeta readRosYaml(const std::filesystem::path& yamlFile);
OccupancyGrid loadRosYaml(const std::filesystem::path& yamlFile);
/// Image pixel values -> cells following nav2's map_io (mode trinary/scale/raw).
OccupancyGrid loadImage(const std::filesystem::path& imageFile, const RosMapMeta& meta);
OccupancyGrid loadMrptGridmap(const std::filesystem::path& file);
OccupancyGrid loadMovingAi(const std::filesystem::path& file, double resolution, const Pose2& origin);

/// Writes IMAGE + YAML: trinary maps as 254 free / 0 occupied / 205 unknown; maps with
/// intermediate values in "raw" mode (pixel = value, 255 = unknown) so every cell survives.
void saveImageWithYaml(const OccupancyGrid& grid, const std::filesystem::path& imageFile);
void saveMrptGridmap(const OccupancyGrid& grid, const std::filesystem::path& file);
void saveMovingAi(const OccupancyGrid& grid, const std::filesystem::path& file);

/// True if every cell is -1, 0 or 100.
bool isTrinary(const OccupancyGrid& grid);

}  // namespace amr::maps
