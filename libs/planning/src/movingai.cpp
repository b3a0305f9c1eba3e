// Moving AI .scen reader and the one definition of the Moving AI -> grid coordinate mapping.
#include "amr/planning/movingai.hpp"

#include <fstream>
#include <sstream>

#include "amr/core/error.hpp"

namespace amr::planning {

Point movingAiCellCentre(int x, int yTop, int mapHeight) { return {x + 0.5, (mapHeight - 1 - yTop) + 0.5}; }

std::vector<ScenProblem> readScen(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throwBadInput(file.string(), "cannot open scenario file");
  std::vector<ScenProblem> out;
  std::string line;
  long lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (lineNo == 1 && line.rfind("version", 0) == 0) continue;
    std::istringstream ss(line);
    ScenProblem p;
    if (!(ss >> p.bucket >> p.map >> p.mapWidth >> p.mapHeight >> p.sx >> p.sy >> p.gx >> p.gy >> p.optimal))
      throwBadInput(file.string(), lineNo, "expected 'bucket map width height sx sy gx gy optimal'");
    if (p.mapWidth <= 0 || p.mapHeight <= 0 || p.sx < 0 || p.sy < 0 || p.gx < 0 || p.gy < 0 ||
        p.sx >= p.mapWidth || p.gx >= p.mapWidth || p.sy >= p.mapHeight || p.gy >= p.mapHeight)
      throwBadInput(file.string(), lineNo, "coordinates outside the stated map size");
    p.id = int(out.size());
    out.push_back(p);
  }
  if (out.empty()) throwBadInput(file.string(), "no problems in scenario file");
  return out;
}

}  // namespace amr::planning
