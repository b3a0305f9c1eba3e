// Landmark CSV reading and writing (amr/core/landmark.hpp).
#include <cmath>
#include <fstream>
#include <cerrno>
#include <climits>
#include <cstdlib>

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
    const auto f = splitCsvLine(line, CsvOptions{',', false, '\0'}, file.string(), n);
    if (f.size() < 3)
      throwBadInput(file.string(), n, "expected the fields id,x,y first, got " + std::to_string(f.size()) + " fields");
    const std::string id = f[0].substr(0, f[0].find_last_not_of(" \t") + 1);
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(id.c_str(), &end, 10);
    if (id.empty() || *end != '\0' || errno != 0 || v < INT_MIN || v > INT_MAX)
      throwBadInput(file.string(), n, "column id: '" + f[0] + "' is not an integer");
    out.push_back({int(v), parseCsvNumber(f[1], file.string(), n, "x"), parseCsvNumber(f[2], file.string(), n, "y")});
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
