// amr-map: inspect, convert, inflate and render occupancy grid maps.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "amr/core/app.hpp"
#include "amr/core/error.hpp"
#include "amr/maps/distance_transform.hpp"
#include "amr/maps/map_canvas.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/maps3d/cloud_io.hpp"

#ifdef AMR_HAVE_FROM_RAWLOG
namespace amr::mapapp {
void addFromRawlogCommand(CLI::App& app);
}
#endif

namespace {
using namespace amr;
using maps::OccupancyGrid;

// Options of map inputs that do not carry their own geometry (images, .map, clouds).
struct InputOptions {
  double resolution = 0;  // 0 = format default
  std::string origin;     // "x,y,yaw"
  double zMin = 0.05, zMax = 2.0;
  bool cloudFree = false;

  void add(CLI::App* cmd) {
    cmd->add_option("--resolution", resolution, "Cell size in metres for images (0.05), .map (1), clouds (0.05)");
    cmd->add_option("--origin", origin, "Pose x,y,yaw of the lower-left corner for images and .map");
    cmd->add_option("--z-min", zMin, "Lower end of the height band projected from .pcd/.bt/.ot")->capture_default_str();
    cmd->add_option("--z-max", zMax, "Upper end of the height band")->capture_default_str();
    cmd->add_flag("--cloud-free", cloudFree, "Cells of a .pcd input without points are free (default unknown)");
  }

  OccupancyGrid load(const std::string& file) const {
    if (maps3d::isPcdFile(file) || maps3d::isOctomapFile(file)) {
      maps3d::ProjectionOptions p;
      p.zMin = zMin;
      p.zMax = zMax;
      p.cloudEmptyCellsFree = cloudFree;
      if (resolution > 0) p.resolution = resolution;
      return maps3d::isPcdFile(file) ? maps3d::loadPcd(file, p) : maps3d::loadOctomap(file, p);
    }
    maps::MapLoadOptions o;
    if (resolution > 0) o.resolution = resolution;
    if (!origin.empty()) {
      const auto v = app::parseNumbers(origin, 3, "--origin");
      o.origin = Pose2{v[0], v[1], v[2]};
    }
    return maps::loadMap(file, o);
  }
};

void save(const OccupancyGrid& g, const std::string& out, double height) {
  if (maps3d::isOctomapFile(out))
    maps3d::saveOctomap(g, out, height);
  else if (maps3d::isPcdFile(out))
    maps3d::savePcd(g, out);
  else
    maps::saveMap(g, out);
}

nlohmann::json describe(const OccupancyGrid& g, const std::string& file) {
  double x0, y0, x1, y1;
  g.bounds(x0, y0, x1, y1);
  const auto c = g.counts();
  return {{"file", file},
          {"width", g.width()},
          {"height", g.height()},
          {"resolution", g.resolution()},
          {"origin", {g.origin().x, g.origin().y, g.origin().yaw}},
          {"bounds", {{"x_min", x0}, {"y_min", y0}, {"x_max", x1}, {"y_max", y1}}},
          {"cells", {{"free", c.free}, {"occupied", c.occupied}, {"unknown", c.unknown}}}};
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"amr-map: inspect, convert, inflate and render occupancy grid maps.\n"
               "Maps: images (.png .pgm .bmp .jpg), ROS map_server .yaml, MRPT .gridmap[.gz], Moving AI .map;\n"
               "convert also reads/writes OctoMap .bt/.ot and PCL .pcd.",
               "amr-map"};
  app::setupApp(app);
  app.require_subcommand(1);

  InputOptions in;
  std::string inFile, outFile;
  bool json = false;
  double height = 2.0, radius = 0, scale = 0;
  std::string unknown = "occupied";

  auto* info = app.add_subcommand("info", "Size, resolution, origin, bounds and cell counts of a map");
  info->add_option("MAP", inFile, "Map file")->required();
  info->add_flag("--json", json, "Print JSON");
  in.add(info);

  auto* convert = app.add_subcommand("convert", "Convert between map formats (by OUT's extension)");
  convert->add_option("IN", inFile, "Input map")->required();
  convert->add_option("OUT", outFile, "Output: .png/.pgm(+.yaml) .yaml .gridmap[.gz] .map .bt .ot .pcd")->required();
  convert->add_option("--height", height, "OctoMap output: extrude occupied cells to this height (m)")
      ->capture_default_str();
  in.add(convert);

  auto* inflateCmd = app.add_subcommand("inflate", "Configuration space of a disc robot (exact Euclidean distance)");
  inflateCmd->add_option("IN", inFile, "Input map")->required();
  inflateCmd->add_option("OUT", outFile, "Output map")->required();
  inflateCmd->add_option("--radius", radius, "Robot radius in metres")->required();
  inflateCmd->add_option("--unknown", unknown, "Unknown cells count as: occupied|free")
      ->check(CLI::IsMember({"occupied", "free"}))
      ->capture_default_str();
  in.add(inflateCmd);

  auto* render = app.add_subcommand("render", "Render a map to PNG with a scale bar");
  render->add_option("IN", inFile, "Input map")->required();
  render->add_option("OUT", outFile, "Output .png")->required();
  render->add_option("--scale", scale, "Pixels per cell (default: fit about 1000 px)");
  in.add(render);

#ifdef AMR_HAVE_FROM_RAWLOG
  amr::mapapp::addFromRawlogCommand(app);
#endif

  return app::guardedMain(app, argc, argv, [&]() -> int {
    if (info->parsed()) {
      const auto g = in.load(inFile);
      const auto d = describe(g, inFile);
      if (json) {
        std::cout << d.dump(2) << "\n";
      } else {
        const auto& b = d["bounds"];
        std::printf("%s: %d x %d cells, resolution %g m, origin (%g, %g, %g)\n", inFile.c_str(), g.width(),
                    g.height(), g.resolution(), g.origin().x, g.origin().y, g.origin().yaw);
        std::printf("bounds: x [%g, %g] y [%g, %g] m\n", b["x_min"].get<double>(), b["x_max"].get<double>(),
                    b["y_min"].get<double>(), b["y_max"].get<double>());
        const auto c = g.counts();
        std::printf("cells: %zu free, %zu occupied, %zu unknown\n", c.free, c.occupied, c.unknown);
      }
    } else if (convert->parsed()) {
      save(in.load(inFile), outFile, height);
      std::cerr << "amr-map: wrote " << outFile << "\n";
    } else if (inflateCmd->parsed()) {
      if (!(radius >= 0)) throw BadInput("--radius must be >= 0");
      save(maps::inflate(in.load(inFile), radius, unknown == "occupied"), outFile, height);
      std::cerr << "amr-map: wrote " << outFile << "\n";
    } else if (render->parsed()) {
      maps::renderMap(in.load(inFile), outFile, scale);
      std::cerr << "amr-map: wrote " << outFile << "\n";
    }
    return 0;
  });
}
