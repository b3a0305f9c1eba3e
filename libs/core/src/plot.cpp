// Figures as data -> PNG through matplotlib (libs/core/python/amr_plots.py). Base64 for data: URIs (RFC 4648).
// spawnWithOutput (process.hpp) lives here too: the renderer is its first user in core.
#include "amr/core/plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "amr/core/atomic_file.hpp"
#include "amr/core/process.hpp"

#ifndef AMR_CORE_PYTHON_DIR
#define AMR_CORE_PYTHON_DIR ""
#endif

extern char** environ;

namespace amr {
namespace fs = std::filesystem;

fs::path plotScript() {
  if (const char* env = std::getenv("AMR_PLOT_SCRIPT")) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "amr" / "amr_plots.py";
    if (fs::exists(installed)) return installed;
  }
  return fs::path(AMR_CORE_PYTHON_DIR) / "amr_plots.py";
}

namespace {

nlohmann::json toJson(const Figure& f) {
  static const char* kinds[] = {"box", "line", "bar", "grouped_bar"};
  nlohmann::json s = {{"kind", kinds[int(f.kind)]}, {"file", f.file},   {"title", f.title},
                      {"xlabel", f.xlabel},        {"ylabel", f.ylabel}, {"categories", f.categories},
                      {"log", f.logScale},         {"logx", f.logX},        {"equal", f.equalAspect}, {"columns", f.columns},
                      {"width", f.width},          {"height", f.height}};
  s["series"] = nlohmann::json::array();
  for (const auto& se : f.series) {
    auto finite = [](const std::vector<double>& v) {
      nlohmann::json a = nlohmann::json::array();
      for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
      return a;
    };
    s["series"].push_back({{"label", se.label}, {"x", finite(se.x)}, {"y", finite(se.y)}, {"color", se.color},
                           {"style", se.style}, {"width", se.width}});
  }
  s["panels"] = nlohmann::json::array();
  for (const auto& p : f.panels) s["panels"].push_back(toJson(p));
  return s;
}

/// Runs argv with stdout and stderr into `log`; returns the exit status (-1: could not start).
int runTo(const std::vector<std::string>& argv, const fs::path& log) {
  const pid_t pid = spawnWithOutput(argv, log);
  if (pid < 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::vector<fs::path> renderFigures(const std::vector<Figure>& figures, const fs::path& dir,
                                    const RenderOptions& options) {
  std::vector<fs::path> files;
  if (figures.empty()) return files;
  ensureDirectory(dir);
  nlohmann::json spec = nlohmann::json::array();
  for (const auto& f : figures) {
    spec.push_back(toJson(f));
    files.push_back(dir / f.file);
  }
  const std::string tag = ".plot-" + std::to_string(::getpid());
  const fs::path specFile = options.keepSpec ? dir / "figures.json" : dir / (tag + ".json");
  const fs::path log = dir / (tag + ".log");
  writeFileAtomically(specFile, spec.dump() + "\n");
  const fs::path script = plotScript();
  std::error_code ec;
  if (!fs::exists(script)) throw std::runtime_error("plot script not found: " + script.string());
  // Debian's interpreter (python3-matplotlib) rather than whatever python3 comes first on PATH.
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const int code = runTo({python, script.string(), specFile.string(), dir.string()}, log);
  if (!options.keepSpec) fs::remove(specFile, ec);
  if (code != 0) {
    std::ifstream in(log);
    std::string msg((std::istreambuf_iterator<char>(in)), {});
    fs::remove(log, ec);
    throw std::runtime_error("plotting failed (python3-matplotlib installed?): " + msg.substr(0, 400));
  }
  fs::remove(log, ec);
  if (options.pruneOthers)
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

}  // namespace amr

namespace amr {

pid_t spawnWithOutput(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (err.empty())
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
  else
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

}  // namespace amr
