// Experiment manifests: YAML (yaml-cpp) -> the product datasets x methods x parameter values x seeds,
// validated before anything runs (apps exist, dataset files exist, every option is one the app's --help lists,
// every command passes the app's own --check).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <atomic>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "amr/core/error.hpp"
#include "amr/eval/experiment.hpp"

namespace amr::eval {
namespace fs = std::filesystem;

nlohmann::json RunSpec::job() const {
  nlohmann::json j = {{"id", id}, {"dataset", dataset}, {"method", method}, {"app", app},
                      {"params", params}, {"sample_params", sampleParams}, {"command", argv}};
  j["seed"] = seed ? nlohmann::json(*seed) : nlohmann::json(nullptr);
  return j;
}

std::string shellQuote(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:@%") ==
                        std::string::npos)
    return w;
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

namespace {

struct Dataset {
  std::string name;
  std::map<std::string, std::string> values;  // files (absolute) and plain values
};

std::string scalarText(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : std::string(); }

std::vector<std::string> wordsOf(const YAML::Node& n, const std::string& where, const std::string& file) {
  std::vector<std::string> out;
  if (!n) return out;
  if (n.IsScalar()) {
    std::istringstream ss(n.Scalar());
    std::string w;
    while (ss >> w) out.push_back(w);
  } else if (n.IsSequence()) {
    for (const auto& x : n) out.push_back(scalarText(x));
  } else {
    throwBadInput(file, where + ": expected a string or a list of words");
  }
  return out;
}

std::string sanitize(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return o;
}

/// Replaces {key} placeholders; an unknown key is bad input.
std::string substitute(const std::string& word, const std::map<std::string, std::string>& vars,
                       const std::string& file, const std::string& where) {
  std::string out;
  size_t i = 0;
  while (i < word.size()) {
    const size_t a = word.find('{', i);
    if (a == std::string::npos) {
      out += word.substr(i);
      break;
    }
    const size_t b = word.find('}', a);
    if (b == std::string::npos) throwBadInput(file, where + ": unclosed '{' in '" + word + "'");
    const std::string key = word.substr(a + 1, b - a - 1);
    const auto it = vars.find(key);
    if (it == vars.end()) throwBadInput(file, where + ": unknown placeholder {" + key + "} in '" + word + "'");
    out += word.substr(i, a - i) + it->second;
    i = b + 1;
  }
  return out;
}

std::optional<fs::path> findExecutable(const std::string& app, const std::vector<fs::path>& dirs) {
  auto ok = [](const fs::path& p) { return fs::is_regular_file(p) && ::access(p.c_str(), X_OK) == 0; };
  if (app.find('/') != std::string::npos) return ok(app) ? std::optional<fs::path>(fs::absolute(app)) : std::nullopt;
  for (const auto& d : dirs)
    if (ok(d / app)) return fs::absolute(d / app);
  if (const char* path = std::getenv("PATH")) {
    std::stringstream ss(path);
    std::string d;
    while (std::getline(ss, d, ':'))
      if (!d.empty() && ok(fs::path(d) / app)) return fs::path(d) / app;
  }
  return std::nullopt;
}

/// Runs argv (stdout and stderr together); returns the output and the exit status (-1: not started).
std::pair<std::string, int> runCaptured(const std::vector<std::string>& argv) {
  std::string cmd;
  for (const auto& a : argv) cmd += shellQuote(a) + " ";
  cmd += "2>&1";
  std::string out;
  int code = -1;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int st = ::pclose(p);
    code = st >= 0 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  return {out, code};
}

std::string captureOutput(const std::vector<std::string>& argv) { return runCaptured(argv).first; }

/// The options and subcommands a CLI11 app lists in its --help.
struct HelpInfo {
  std::set<std::string> options, subcommands;
};

HelpInfo parseHelp(const std::string& text) {
  HelpInfo h;
  std::istringstream ss(text);
  std::string line;
  bool inSub = false;
  static const std::regex opt(R"((?:^|[\s,])(--?[A-Za-z][A-Za-z0-9_-]*))");
  while (std::getline(ss, line)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      inSub = true;
      continue;
    }
    if (!line.empty() && line[0] != ' ') inSub = false;
    if (inSub) {
      std::istringstream ls(line);
      std::string w;
      if (ls >> w) h.subcommands.insert(w);
      continue;
    }
    // Option lines start with whitespace then '-'; take the names before the description.
    const size_t first = line.find_first_not_of(' ');
    if (first == std::string::npos || line[first] != '-') continue;
    const std::string head = line.substr(first, line.find("  ", first) - first);
    for (std::sregex_iterator it(head.begin(), head.end(), opt), end; it != end; ++it) h.options.insert((*it)[1]);
  }
  return h;
}

/// Checks every option word of an amr-* command against `app [subcommand] --help`.
void checkOptions(const RunSpec& run, const std::string& file, std::map<std::string, HelpInfo>& cache) {
  auto help = [&](const std::vector<std::string>& cmd) -> const HelpInfo& {
    std::string key;
    for (const auto& c : cmd) key += c + " ";
    auto it = cache.find(key);
    if (it == cache.end()) {
      auto argv = cmd;
      argv.push_back("--help");
      it = cache.emplace(key, parseHelp(captureOutput(argv))).first;
    }
    return it->second;
  };
  const HelpInfo& top = help({run.argv[0]});
  if (top.options.empty())
    throwBadInput(file, "method '" + run.method + "': " + run.app + " --help lists no options (is it an amr app?)");
  const HelpInfo* h = &top;
  size_t i = 1;
  std::string where = run.app;
  if (run.argv.size() > 1 && top.subcommands.count(run.argv[1])) {
    h = &help({run.argv[0], run.argv[1]});
    where += " " + run.argv[1];
    i = 2;
  } else if (!top.subcommands.empty() && top.options.size() <= 4) {
    // Only --help/--version/--config at the top: a subcommand is required.
    throwBadInput(file, "method '" + run.method + "': " + run.app + " needs a subcommand (" +
                            (run.argv.size() > 1 ? "'" + run.argv[1] + "' is not one" : std::string("none given")) + ")");
  }
  for (; i < run.argv.size(); ++i) {
    const std::string& w = run.argv[i];
    if (w.size() < 2 || w[0] != '-' || !(std::isalpha(static_cast<unsigned char>(w[1])) || w[1] == '-')) continue;
    const std::string name = w.substr(0, w.find('='));
    if (name == "--") continue;
    if (!h->options.count(name))
      throwBadInput(file, "method '" + run.method + "': " + where + " does not accept " + name + " (see " + where +
                              " --help)");
  }
}

}  // namespace

Manifest loadManifest(const fs::path& file, const fs::path& outDir, const fs::path& selfExe) {
  const std::string F = file.string();
  if (!fs::is_regular_file(file)) throwBadInput(F, "no such manifest");
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(F);
  } catch (const YAML::Exception& e) {
    throwBadInput(F, long(e.mark.line + 1), e.msg);
  }
  if (!doc.IsMap()) throwBadInput(F, "expected a mapping with datasets: and methods:");
  Manifest m;
  m.file = fs::absolute(file);
  m.name = doc["name"] ? scalarText(doc["name"]) : file.stem().string();
  const fs::path root = fs::absolute(m.file.parent_path() / (doc["root"] ? scalarText(doc["root"]) : ".")).lexically_normal();
  std::vector<fs::path> binDirs;
  for (const auto& b : wordsOf(doc["bin"], "bin", F)) binDirs.push_back(root / b);
  binDirs.push_back(fs::absolute(selfExe).parent_path());

  std::vector<long> seeds;
  if (doc["seeds"]) {
    if (!doc["seeds"].IsSequence()) throwBadInput(F, "seeds: expected a list of integers");
    for (const auto& s : doc["seeds"]) {
      try {
        seeds.push_back(s.as<long>());
      } catch (const YAML::Exception&) {
        throwBadInput(F, long(s.Mark().line + 1), "seeds: '" + scalarText(s) + "' is not an integer");
      }
    }
  }

  std::vector<Dataset> datasets;
  if (!doc["datasets"] || !doc["datasets"].IsSequence()) throwBadInput(F, "datasets: expected a list");
  for (const auto& d : doc["datasets"]) {
    Dataset ds;
    ds.name = scalarText(d["name"]);
    if (ds.name.empty()) throwBadInput(F, long(d.Mark().line + 1), "a dataset without a name");
    for (const auto& kv : d["files"]) {
      const std::string key = kv.first.Scalar();
      const fs::path p = (root / kv.second.Scalar()).lexically_normal();
      if (!fs::exists(p))
        throwBadInput(F, long(kv.second.Mark().line + 1),
                      "dataset '" + ds.name + "': file " + key + " '" + kv.second.Scalar() + "' not found (" +
                          p.string() + ")");
      ds.values[key] = p.string();
    }
    for (const auto& kv : d["values"]) ds.values[kv.first.Scalar()] = scalarText(kv.second);
    datasets.push_back(std::move(ds));
  }

  std::map<std::string, HelpInfo> helpCache;
  std::set<std::string> ids;
  if (!doc["methods"] || !doc["methods"].IsSequence()) throwBadInput(F, "methods: expected a list");
  for (const auto& me : doc["methods"]) {
    const std::string name = scalarText(me["name"]), app = scalarText(me["app"]);
    const long line = long(me.Mark().line + 1);
    if (name.empty() || app.empty()) throwBadInput(F, line, "a method needs name: and app:");
    const auto exe = findExecutable(app, binDirs);
    if (!exe) throwBadInput(F, line, "method '" + name + "': unknown app '" + app + "' (not found beside amr-eval, in bin: or on PATH)");
    const auto words = wordsOf(me["args"], "method '" + name + "': args", F);
    bool usesSeed = false, usesOut = false;
    for (const auto& w : words) {
      usesSeed |= w.find("{seed}") != std::string::npos;
      usesOut |= w.find("{out}") != std::string::npos;
    }
    // Parameter grid: key -> values; keys starting with '-' are appended as options.
    // `samples` are expanded the same way but are repetitions (like seeds), not variants, in reports.
    std::vector<std::pair<std::string, std::vector<std::string>>> grid;
    std::set<std::string> sampleKeys;
    for (const char* section : {"params", "samples"})
      for (const auto& kv : me[section]) {
        std::vector<std::string> vals;
        if (kv.second.IsSequence())
          for (const auto& v : kv.second) vals.push_back(scalarText(v));
        else
          vals.push_back(scalarText(kv.second));
        if (vals.empty()) throwBadInput(F, line, "method '" + name + "': parameter " + kv.first.Scalar() + " has no values");
        grid.emplace_back(kv.first.Scalar(), vals);
        if (std::string(section) == "samples") sampleKeys.insert(kv.first.Scalar());
      }
    std::set<std::string> onlyDatasets;
    for (const auto& d : wordsOf(me["datasets"], "method '" + name + "': datasets", F)) {
      bool found = false;
      for (const auto& ds : datasets) found |= ds.name == d;
      if (!found) throwBadInput(F, line, "method '" + name + "': no dataset named '" + d + "'");
      onlyDatasets.insert(d);
    }
    const std::vector<std::optional<long>> seedList = [&] {
      std::vector<std::optional<long>> v;
      if (usesSeed) {
        if (seeds.empty()) throwBadInput(F, line, "method '" + name + "' uses {seed} but the manifest lists no seeds:");
        for (long s : seeds) v.push_back(s);
      } else {
        v.push_back(std::nullopt);
      }
      return v;
    }();
    for (const auto& ds : datasets) {
      if (!onlyDatasets.empty() && !onlyDatasets.count(ds.name)) continue;
      size_t combos = 1;
      for (const auto& g : grid) combos *= g.second.size();
      for (size_t c = 0; c < combos; ++c) {
        for (const auto& seed : seedList) {
          RunSpec r;
          r.dataset = ds.name;
          r.method = name;
          r.app = me["tool"] ? scalarText(me["tool"]) : fs::path(app).filename().string();
          r.seed = seed;
          r.writesRunLog = fs::path(app).filename().string().rfind("amr-", 0) == 0;
          std::string id = sanitize(ds.name) + "." + sanitize(name);
          auto vars = ds.values;
          vars["dataset"] = ds.name;
          vars["root"] = root.string();
          vars["bin"] = binDirs.back().string();  // where amr-eval is
          if (seed) vars["seed"] = std::to_string(*seed);
          std::vector<std::string> extra;
          size_t k = c;
          for (const auto& [key, vals] : grid) {
            const std::string& v = vals[k % vals.size()];
            k /= vals.size();
            const std::string bare = key.substr(key.find_first_not_of('-'));
            r.params[bare] = v;
            if (sampleKeys.count(key)) r.sampleParams.push_back(bare);
            vars[bare] = v;
            id += "." + sanitize(bare) + "=" + sanitize(v);
            if (key[0] == '-' && v != "false") {
              extra.push_back(key);
              if (v != "true") extra.push_back(v);
            }
          }
          if (seed) id += ".s" + std::to_string(*seed);
          if (!ids.insert(id).second) throwBadInput(F, line, "method '" + name + "': run id '" + id + "' appears twice");
          r.id = id;
          r.dir = fs::absolute(outDir) / "runs" / id;
          vars["out"] = r.dir.string();
          r.argv.push_back(exe->string());
          const std::string where = "method '" + name + "', dataset '" + ds.name + "'";
          for (const auto& w : words) r.argv.push_back(substitute(w, vars, F, where));
          for (const auto& w : extra) r.argv.push_back(w);
          if (!usesOut) {
            r.argv.push_back("-o");
            r.argv.push_back(r.dir.string());
          }
          if (r.writesRunLog) checkOptions(r, F, helpCache);
          m.runs.push_back(std::move(r));
        }
      }
    }
  }
  if (m.runs.empty()) throwBadInput(F, "the manifest expands to no runs");
  return m;
}

/// Parameter values: every amr-* command whose app has --check runs once with it (in parallel, nothing is
/// written); exit 2 means the app rejects the command, and its message names the run. Complete runs are
/// not checked again.
void checkRuns(const Manifest& m, const std::vector<std::string>& only) {
  const std::string file = m.file.string();
  std::map<std::string, bool> hasCheck;  // per executable, from its --help
  std::vector<const RunSpec*> todo;
  for (const auto& r : m.runs) {
    if (!r.writesRunLog || runIsComplete(r)) continue;
    if (!only.empty() && std::find(only.begin(), only.end(), r.id) == only.end()) continue;
    auto it = hasCheck.find(r.argv[0]);
    if (it == hasCheck.end())
      it = hasCheck.emplace(r.argv[0], parseHelp(captureOutput({r.argv[0], "--help"})).options.count("--check") > 0).first;
    if (it->second) todo.push_back(&r);
  }
  std::vector<std::pair<std::string, int>> results(todo.size());
  std::atomic<size_t> next{0};
  const unsigned workers = std::max(1u, std::min({4u, std::thread::hardware_concurrency(), unsigned(todo.size())}));
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < workers; ++w)
    pool.emplace_back([&] {
      for (size_t i; (i = next++) < todo.size();) {
        auto argv = todo[i]->argv;
        argv.insert(argv.begin() + 1, "--check");  // before any subcommand: a top-level flag
        results[i] = runCaptured(argv);
      }
    });
  for (auto& t : pool) t.join();
  for (size_t i = 0; i < todo.size(); ++i) {
    if (results[i].second != kExitBadInput) continue;  // other failures are the run's to record
    std::string msg, line;
    std::istringstream ss(results[i].first);
    while (std::getline(ss, line))
      if (!line.empty()) msg = line;
    const std::string tag = ": error: ";
    if (const size_t k = msg.find(tag); k != std::string::npos) msg = msg.substr(k + tag.size());
    throwBadInput(file, "method '" + todo[i]->method + "', dataset '" + todo[i]->dataset + "' (run " + todo[i]->id +
                            "): " + todo[i]->app + " rejects it: " + msg);
  }
}


}  // namespace amr::eval
