// Figures as data -> PNG through matplotlib (libs/eval/python/amr_plots.py). Base64 for data: URIs (RFC 4648).
#include "amr/eval/plot_layer.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "amr/core/atomic_file.hpp"
#include "amr/eval/experiment.hpp"

#ifndef AMR_EVAL_PYTHON_DIR
#define AMR_EVAL_PYTHON_DIR ""
#endif

namespace amr::eval {
namespace fs = std::filesystem;

fs::path plotScript() {
  if (const char* env = std::getenv("AMR_PLOT_SCRIPT")) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "amr" / "amr_plots.py";
    if (fs::exists(installed)) return installed;
  }
  return fs::path(AMR_EVAL_PYTHON_DIR) / "amr_plots.py";
}

std::vector<fs::path> renderFigures(const std::vector<Figure>& figures, const fs::path& dir) {
  std::vector<fs::path> files;
  if (figures.empty()) return files;
  ensureDirectory(dir);
  nlohmann::json spec = nlohmann::json::array();
  for (const auto& f : figures) {
    static const char* kinds[] = {"box", "line", "bar", "grouped_bar"};
    nlohmann::json s = {{"kind", kinds[int(f.kind)]}, {"file", f.file},         {"title", f.title},
                        {"xlabel", f.xlabel},        {"ylabel", f.ylabel},     {"categories", f.categories},
                        {"log", f.logScale}};
    s["series"] = nlohmann::json::array();
    for (const auto& se : f.series) {
      nlohmann::json y = nlohmann::json::array();
      for (double v : se.y) y.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
      s["series"].push_back({{"label", se.label}, {"x", se.x}, {"y", y}});
    }
    spec.push_back(s);
    files.push_back(dir / f.file);
  }
  const fs::path specFile = dir / "figures.json";
  writeFileAtomically(specFile, spec.dump() + "\n");
  const fs::path script = plotScript();
  if (!fs::exists(script)) throw std::runtime_error("plot script not found: " + script.string());
  const fs::path log = dir / "plot.log";
  // Debian's interpreter (python3-matplotlib) rather than whatever python3 comes first on PATH.
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = python + " " + shellQuote(script.string()) + " " + shellQuote(specFile.string()) + " " +
                          shellQuote(dir.string()) + " > " + shellQuote(log.string()) + " 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::ifstream in(log);
    std::string msg((std::istreambuf_iterator<char>(in)), {});
    throw std::runtime_error("plotting failed (python3-matplotlib installed?): " + msg.substr(0, 400));
  }
  std::error_code ec;
  fs::remove(log, ec);
  for (const auto& e : fs::directory_iterator(dir))  // pictures of an earlier report that this one has not
    if (e.path().extension() == ".png" && std::find(files.begin(), files.end(), e.path()) == files.end())
      fs::remove(e.path(), ec);
  return files;
}

std::string base64File(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string data((std::istreambuf_iterator<char>(in)), {});
  static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  for (size_t i = 0; i < data.size(); i += 3) {
    const unsigned n = (unsigned char)data[i] << 16 | (i + 1 < data.size() ? (unsigned char)data[i + 1] << 8 : 0) |
                       (i + 2 < data.size() ? (unsigned char)data[i + 2] : 0);
    out += tbl[n >> 18 & 63];
    out += tbl[n >> 12 & 63];
    out += i + 1 < data.size() ? tbl[n >> 6 & 63] : '=';
    out += i + 2 < data.size() ? tbl[n & 63] : '=';
  }
  return out;
}

}  // namespace amr::eval
