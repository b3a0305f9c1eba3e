#include "amr/maps/map_io.hpp"

#include <cctype>
#include <cstring>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"

namespace amr::maps {
namespace fs = std::filesystem;

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
void requireFile(const fs::path& file) {
  if (!fs::exists(file)) throwBadInput(file.string(), "no such file");
  if (!fs::is_regular_file(file)) throwBadInput(file.string(), "not a regular file");
}
}  // namespace

MapFormat mapFormatOf(const fs::path& file) {
  const std::string n = lower(file.filename().string());
  for (const char* e : {".png", ".pgm", ".bmp", ".jpg", ".jpeg"})
    if (endsWith(n, e)) return MapFormat::Image;
  if (endsWith(n, ".yaml") || endsWith(n, ".yml")) return MapFormat::RosYaml;
  if (endsWith(n, ".gridmap") || endsWith(n, ".gridmap.gz")) return MapFormat::MrptGridmap;
  if (endsWith(n, ".map")) return MapFormat::MovingAi;
  return MapFormat::Unknown;
}

bool isTrinary(const OccupancyGrid& grid) {
  return std::all_of(grid.cells().begin(), grid.cells().end(), [](int8_t v) {
    return v == OccupancyGrid::kUnknown || v == OccupancyGrid::kFree || v == OccupancyGrid::kOccupied;
  });
}

// ---------------------------------------------------------------- ROS map_server YAML
RosMapMeta readRosYaml(const fs::path& yamlFile) {
  requireFile(yamlFile);
  const std::string f = yamlFile.string();
  YAML::Node y;
  try {
    y = YAML::LoadFile(f);
  } catch (const YAML::Exception& e) {
    throwBadInput(f, std::string("not valid YAML (") + e.what() + ")");
  }
  if (!y.IsMap()) throwBadInput(f, "not a map_server YAML (top level is not a mapping)");
  RosMapMeta m;
  auto get = [&](const char* key, auto& out, bool required) {
    if (!y[key]) {
      if (required) throwBadInput(f, std::string("missing field '") + key + "'");
      return;
    }
    try {
      out = y[key].as<std::decay_t<decltype(out)>>();
    } catch (const YAML::Exception&) {
      throwBadInput(f, std::string("field '") + key + "' has the wrong type");
    }
  };
  get("image", m.image, true);
  get("resolution", m.resolution, true);
  int negate = 0;
  get("negate", negate, false);
  m.negate = negate != 0;
  get("occupied_thresh", m.occupiedThresh, false);
  get("free_thresh", m.freeThresh, false);
  get("mode", m.mode, false);
  std::vector<double> origin;
  get("origin", origin, true);
  if (origin.size() != 3) throwBadInput(f, "field 'origin' must be [x, y, yaw]");
  m.origin = {origin[0], origin[1], origin[2]};
  if (!(m.resolution > 0) || !std::isfinite(m.resolution))
    throwBadInput(f, "field 'resolution' must be positive, got " + std::to_string(m.resolution));
  if (!(m.freeThresh >= 0 && m.occupiedThresh <= 1 && m.freeThresh < m.occupiedThresh))
    throwBadInput(f, "need 0 <= free_thresh < occupied_thresh <= 1");
  if (m.mode != "trinary" && m.mode != "scale" && m.mode != "raw")
    throwBadInput(f, "field 'mode' must be trinary, scale or raw, got '" + m.mode + "'");
  fs::path img(m.image);
  if (img.is_relative()) img = yamlFile.parent_path() / img;
  m.image = img.string();
  return m;
}

OccupancyGrid loadRosYaml(const fs::path& yamlFile) {
  const RosMapMeta meta = readRosYaml(yamlFile);
  if (!fs::exists(meta.image))
    throwBadInput(yamlFile.string(), "field 'image': file " + meta.image + " does not exist");
  return loadImage(meta.image, meta);
}

// OpenCV picks a decoder by the file's signature, not its name, and some of the decoders behind it do not
// survive damaged input (fuzzing: a file named .pgm with "DICM" at byte 128 went to GDCM, which aborts on
// an assertion). Map images are PNG, PNM (PGM/PPM/PBM), BMP, JPEG or TIFF: only their signatures are let
// through, in OpenCV's own form, and those decoders come before the others in its list.
static void requireMapImageSignature(const fs::path& file) {
  unsigned char b[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::ifstream in(file, std::ios::binary);
  in.read(reinterpret_cast<char*>(b), sizeof b);
  const auto n = in.gcount();
  const auto is = [&](const char* sig, int len) { return n >= len && std::memcmp(b, sig, size_t(len)) == 0; };
  const bool pnm = n >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace(b[2]);
  if (pnm || is("\x89PNG\r\n\x1a\n", 8) || is("BM", 2) || is("\xff\xd8\xff", 3) || is("II*\0", 4) ||
      is("MM\0*", 4))
    return;
  throwBadInput(file.string(), "not a map image (PNG, PGM/PPM/PBM, BMP, JPEG or TIFF by its first bytes)");
}

// Follows nav2_map_server's loadMapFromFile(): shade = mean of the colour channels in [0, 1],
// occ = negate ? shade : 1 - shade; trinary: occ > occupied_thresh -> 100, occ < free_thresh -> 0,
// else -1; scale: the same ends, in between rint(99 * (occ - free) / (occ_th - free)) and
// transparent pixels unknown; raw: value = round(shade * 255), outside [0, 100] unknown.
OccupancyGrid loadImage(const fs::path& imageFile, const RosMapMeta& meta) {
  requireFile(imageFile);
  const std::string f = imageFile.string();
  requireMapImageSignature(imageFile);
  cv::Mat img;
  try {
    img = cv::imread(f, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
  }
  if (img.empty()) throwBadInput(f, "not a readable image");
  if (img.depth() != CV_8U) {
    cv::Mat tmp;
    img.convertTo(tmp, CV_8U, img.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
    img = tmp;
  }
  const int w = img.cols, h = img.rows, ch = img.channels();
  OccupancyGrid grid(w, h, meta.resolution, meta.origin, OccupancyGrid::kUnknown);
  const int colorCh = ch >= 3 ? 3 : 1;
  const bool hasAlpha = ch == 4 || ch == 2;
  for (int r = 0; r < h; ++r) {
    const uint8_t* p = img.ptr<uint8_t>(r);
    const int row = h - 1 - r;
    for (int c = 0; c < w; ++c, p += ch) {
      double sum = 0;
      for (int k = 0; k < colorCh; ++k) sum += p[k];
      const double shade = sum / colorCh / 255.0;
      const double alpha = hasAlpha ? p[ch - 1] / 255.0 : 1.0;
      const double occ = meta.negate ? shade : 1.0 - shade;
      int8_t v;
      if (meta.mode == "raw") {
        const double pct = std::round(shade * 255.0);
        v = (pct >= 0 && pct <= 100) ? static_cast<int8_t>(pct) : OccupancyGrid::kUnknown;
      } else if (occ > meta.occupiedThresh) {
        v = OccupancyGrid::kOccupied;
      } else if (occ < meta.freeThresh) {
        v = OccupancyGrid::kFree;
      } else if (meta.mode == "trinary" || alpha < 1.0) {
        v = OccupancyGrid::kUnknown;
      } else {
        v = static_cast<int8_t>(
            std::rint(99.0 * (occ - meta.freeThresh) / (meta.occupiedThresh - meta.freeThresh)));
      }
      grid.at(c, row) = v;
    }
  }
  return grid;
}

void saveImageWithYaml(const OccupancyGrid& grid, const fs::path& imageFile) {
  const bool trinary = isTrinary(grid);
  cv::Mat img(grid.height(), grid.width(), CV_8UC1);
  for (int r = 0; r < grid.height(); ++r) {
    uint8_t* p = img.ptr<uint8_t>(grid.height() - 1 - r);
    for (int c = 0; c < grid.width(); ++c) {
      const int8_t v = grid.at(c, r);
      if (trinary)
        p[c] = v < 0 ? 205 : (v >= OccupancyGrid::kOccupiedFrom ? 0 : 254);
      else
        p[c] = v < 0 ? 255 : static_cast<uint8_t>(v);
    }
  }
  fs::path yamlFile = imageFile;
  yamlFile.replace_extension(".yaml");
  AtomicPath imgTmp(imageFile);
  bool ok = false;
  try {
    ok = cv::imwrite(imgTmp.temp().string(), img);
  } catch (const cv::Exception&) {
  }
  if (!ok) throwBadInput(imageFile.string(), "cannot write image (unsupported extension or folder)");
  std::ostringstream y;
  const Pose2& o = grid.origin();
  y << "image: " << imageFile.filename().string() << "\n"
    << "mode: " << (trinary ? "trinary" : "raw") << "\n"
    << "resolution: " << formatNumber(grid.resolution()) << "\n"
    << "origin: [" << formatNumber(o.x) << ", " << formatNumber(o.y) << ", " << formatNumber(o.yaw) << "]\n"
    << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  AtomicFile yf(yamlFile);
  yf.stream() << y.str();
  imgTmp.commit();
  yf.commit();
}

// ---------------------------------------------------------------- Moving AI .map
OccupancyGrid loadMovingAi(const fs::path& file, double resolution, const Pose2& origin) {
  requireFile(file);
  const std::string f = file.string();
  std::ifstream in(file);
  if (!in) throwBadInput(f, "cannot open");
  std::string line, key;
  long lineNo = 0;
  long width = -1, height = -1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ss(line);
    ss >> key;
    if (key == "type") continue;
    if (key == "height" || key == "width") {
      long v = -1;
      if (!(ss >> v) || v <= 0) throwBadInput(f, lineNo, "bad " + key + " value");
      (key == "height" ? height : width) = v;
    } else if (key == "map") {
      break;
    } else {
      throwBadInput(f, lineNo, "unexpected header line '" + line + "' (expected type/height/width/map)");
    }
  }
  if (width <= 0 || height <= 0) throwBadInput(f, "missing 'height'/'width' header or 'map' line");
  if (double(width) * double(height) > double(OccupancyGrid::kMaxCells))
    throwBadInput(f, "absurd size " + std::to_string(width) + "x" + std::to_string(height));
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() && long(rows.size()) == height) continue;
    if (long(rows.size()) == height) throwBadInput(f, lineNo, "more rows than 'height'");
    if (long(line.size()) != width)
      throwBadInput(f, lineNo,
                    "row has " + std::to_string(line.size()) + " cells, 'width' says " + std::to_string(width));
    rows.push_back(line);
  }
  if (long(rows.size()) != height)
    throwBadInput(f, "has " + std::to_string(rows.size()) + " rows, 'height' says " + std::to_string(height));
  OccupancyGrid grid(int(width), int(height), resolution, origin);
  for (long r = 0; r < height; ++r)
    for (long c = 0; c < width; ++c) {
      int8_t v;
      switch (rows[r][c]) {
        case '.': case 'G': case 'S': v = OccupancyGrid::kFree; break;
        case '@': case 'T': case 'W': v = OccupancyGrid::kOccupied; break;
        case 'O': v = OccupancyGrid::kUnknown; break;
        default:
          throwBadInput(f, lineNo - height + 1 + r, std::string("unknown terrain '") + rows[r][c] + "'");
      }
      grid.at(int(c), int(height - 1 - r)) = v;
    }
  return grid;
}

void saveMovingAi(const OccupancyGrid& grid, const fs::path& file) {
  AtomicFile out(file);
  auto& o = out.stream();
  o << "type octile\nheight " << grid.height() << "\nwidth " << grid.width() << "\nmap\n";
  std::string row(size_t(grid.width()), '.');
  for (int r = grid.height() - 1; r >= 0; --r) {
    for (int c = 0; c < grid.width(); ++c) {
      const int8_t v = grid.at(c, r);
      row[size_t(c)] = v < 0 ? 'O' : (OccupancyGrid::isOccupiedValue(v) ? '@' : '.');
    }
    o << row << '\n';
  }
  out.commit();
}

// ---------------------------------------------------------------- dispatch
OccupancyGrid loadMap(const fs::path& file, const MapLoadOptions& opt) {
  const Pose2 origin = opt.origin.value_or(Pose2{});
  switch (mapFormatOf(file)) {
    case MapFormat::RosYaml: {
      OccupancyGrid g = loadRosYaml(file);
      if (opt.origin) g.setOrigin(*opt.origin);
      return g;
    }
    case MapFormat::Image: {
      RosMapMeta meta;
      meta.resolution = opt.resolution.value_or(0.05);
      meta.origin = origin;
      meta.negate = opt.negate;
      meta.occupiedThresh = opt.occupiedThresh;
      meta.freeThresh = opt.freeThresh;
      if (!(meta.resolution > 0)) throwBadInput(file.string(), "--resolution must be positive");
      return loadImage(file, meta);
    }
    case MapFormat::MrptGridmap: return loadMrptGridmap(file);
    case MapFormat::MovingAi: {
      const double res = opt.resolution.value_or(1.0);
      if (!(res > 0)) throwBadInput(file.string(), "--resolution must be positive");
      return loadMovingAi(file, res, origin);
    }
    case MapFormat::Unknown: break;
  }
  throwBadInput(file.string(),
                "unknown map format (expected .png .pgm .bmp .jpg .yaml .gridmap[.gz] .map)");
}

void saveMap(const OccupancyGrid& grid, const fs::path& file) {
  switch (mapFormatOf(file)) {
    case MapFormat::Image: return saveImageWithYaml(grid, file);
    case MapFormat::RosYaml: {
      fs::path img = file;
      img.replace_extension(".pgm");
      return saveImageWithYaml(grid, img);
    }
    case MapFormat::MrptGridmap: return saveMrptGridmap(grid, file);
    case MapFormat::MovingAi: return saveMovingAi(grid, file);
    case MapFormat::Unknown: break;
  }
  throwBadInput(file.string(), "unknown output map format");
}

}  // namespace amr::maps
