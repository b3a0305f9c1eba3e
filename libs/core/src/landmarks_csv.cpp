// Landmark CSV reading and writing (amr/core/landmark.hpp).
#include <cmath>
#include <fstream>
#include <sstream>

#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"
#include "amr/core/landmark.hpp"

namespace amr {

std::vector<Landmark> readLandmarksCsv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throwBadInput(file.string(), "cannot open landmark CSV");
  std::vector<Landmark> out;
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    if (n == 1 && line.find_first_of("abcdefghijklmnopqrstuvwxyz") != std::string::npos) continue;  // header
    std::stringstream ss(line);
    std::string f[3], extra;
    for (auto& x : f)
      if (!std::getline(ss, x, ',')) throwBadInput(file.string(), n, "expected 3 fields id,x,y");
    if (std::getline(ss, extra, ',')) throwBadInput(file.string(), n, "expected 3 fields id,x,y, got more");
    try {
      size_t u1, u2, u3;
      Landmark lm{std::stoi(f[0], &u1), std::stod(f[1], &u2), std::stod(f[2], &u3)};
      if (f[0].find_first_not_of(" \t", u1) != std::string::npos || f[1].find_first_not_of(" \t", u2) != std::string::npos ||
          f[2].find_first_not_of(" \t", u3) != std::string::npos)
        throw 0;
      if (!std::isfinite(lm.x) || !std::isfinite(lm.y)) throw 0;
      out.push_back(lm);
    } catch (...) {
      throwBadInput(file.string(), n, "not a finite number in id,x,y");
    }
  }
  return out;
}

void writeLandmarksCsv(const std::filesystem::path& file, const std::vector<Landmark>& lms) {
  AtomicFile f(file);
  f.stream() << "id,x,y\n";
  for (const auto& l : lms) f.stream() << l.id << ',' << formatNumber(l.x) << ',' << formatNumber(l.y) << '\n';
  f.commit();
}

}  // namespace amr
