// Runs a manifest's commands on N worker processes (posix_spawn), resumable: a run whose run.json says
// complete (made by the same command) is skipped; a failing run is recorded and the batch goes on.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>

#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"
#include "amr/core/process.hpp"
#include "amr/core/progress.hpp"
#include "amr/core/run_log.hpp"
#include "amr/eval/experiment.hpp"

namespace amr::eval {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxWorkers = 256;
std::atomic<pid_t> g_children[kMaxWorkers];
std::atomic<bool> g_stop{false};

void onSignal(int) {
  g_stop = true;
  for (auto& c : g_children) {
    const pid_t p = c.load();
    if (p > 0) ::kill(p, SIGTERM);
  }
}

std::optional<nlohmann::json> readJson(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (...) {
    return std::nullopt;
  }
}

/// Runs argv with stdout/stderr into files; returns the wait status (and the child's resource use in `ru`).
int spawnAndWait(const std::vector<std::string>& argv, const fs::path& outFile, const fs::path& errFile,
                 std::atomic<pid_t>& slot, struct rusage& ru) {
  const pid_t pid = spawnWithOutput(argv, outFile, errFile);
  if (pid < 0) return -1;
  slot = pid;
  if (g_stop) ::kill(pid, SIGTERM);
  int status = 0;
  while (::wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  slot = 0;
  return status;
}

std::string lastLine(const fs::path& p) {
  std::ifstream in(p);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

struct Outcome {
  std::string status;  // ran, skipped, failed, interrupted
  int exitStatus = 0;
  double seconds = 0;
};

Outcome runOne(const RunSpec& r, std::atomic<pid_t>& slot) {
  Outcome o;
  if (runIsComplete(r)) {
    // Same command, done: only the grouping metadata may have changed (e.g. a parameter moved to samples:).
    if (readJson(r.dir / "job.json") != r.job()) writeFileAtomically(r.dir / "job.json", r.job().dump(2) + "\n");
    o.status = "skipped";
    return o;
  }
  ensureDirectory(r.dir);
  std::error_code ec;
  fs::remove(r.dir / "run.json", ec);  // a stale failed record must not survive the retry
  writeFileAtomically(r.dir / "job.json", r.job().dump(2) + "\n");
  std::vector<const char*> cargv;
  for (const auto& a : r.argv) cargv.push_back(a.c_str());
  // For tools that do not write the run log, the batch writes it (metrics from the run's metrics.json).
  std::optional<RunLog> log;
  if (!r.writesRunLog) {
    log.emplace(r.app, int(cargv.size()), cargv.data(), r.dir);
    log->config() = r.params;
  }
  const auto t0 = std::chrono::steady_clock::now();
  struct rusage ru{};
  const int status = spawnAndWait(r.argv, r.dir / "stdout.txt", r.dir / "stderr.txt", slot, ru);
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The command's own cost, the same measure for amr apps and peers (report: process.* columns).
  auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  writeFileAtomically(r.dir / "process.json",
                      nlohmann::json{{"wall_s", o.seconds}, {"user_s", sec(ru.ru_utime)}, {"sys_s", sec(ru.ru_stime)},
                                     {"max_rss_mb", double(ru.ru_maxrss) / 1024.0}}
                              .dump(2) + "\n");
  const bool signalled = status >= 0 && WIFSIGNALED(status);
  o.exitStatus = status < 0 ? 127 : signalled ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
  const std::string why = status < 0 ? "could not start " + r.argv[0]
                          : signalled ? std::string("killed by signal ") + std::to_string(WTERMSIG(status))
                                      : "exit status " + std::to_string(o.exitStatus) + ": " + lastLine(r.dir / "stderr.txt");
  if (log) {
    if (auto mj = readJson(r.dir / "metrics.json"); mj && mj->is_object()) log->metrics() = *mj;
    if (o.exitStatus == 0)
      log->finish(0);
    else
      log->fail(why, o.exitStatus);
  } else if (!fs::exists(r.dir / "run.json")) {
    RunLog rec(r.app, int(cargv.size()), cargv.data(), r.dir);
    rec.config() = r.params;
    rec.fail(why + " (no run.json written by the app)", o.exitStatus);
  }
  const auto rj = readJson(r.dir / "run.json");
  const bool complete = rj && rj->value("complete", false);
  o.status = complete ? "ran" : (g_stop ? "interrupted" : "failed");
  return o;
}

}  // namespace

bool runIsComplete(const RunSpec& r) {
  const auto rj = readJson(r.dir / "run.json");
  if (!rj || !rj->value("complete", false)) return false;
  const auto job = readJson(r.dir / "job.json");
  return job && (*job)["command"] == nlohmann::json(r.argv);
}

BatchResult runBatch(const Manifest& m, const fs::path& outDir, const BatchOptions& opt) {
  std::vector<const RunSpec*> todo;
  for (const auto& r : m.runs)
    if (opt.only.empty() || std::find(opt.only.begin(), opt.only.end(), r.id) != opt.only.end()) todo.push_back(&r);
  for (const auto& id : opt.only) {
    bool found = false;
    for (const auto& r : m.runs) found |= r.id == id;
    if (!found) throwBadInput(m.file.string(), "--only: no run with id '" + id + "'");
  }
  ensureDirectory(outDir);
  BatchResult res;
  res.total = todo.size();
  std::vector<Outcome> outcomes(todo.size());
  const int workers = std::max(1, std::min({opt.jobs, kMaxWorkers, int(todo.size())}));
  g_stop = false;
  struct sigaction sa{}, oldInt{}, oldTerm{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &oldInt);
  sigaction(SIGTERM, &sa, &oldTerm);
  std::atomic<size_t> next{0}, done{0};
  std::mutex mu;
  Progress progress("batch " + m.name, todo.size());
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      while (!g_stop) {
        const size_t i = next++;
        if (i >= todo.size()) break;
        try {
          outcomes[i] = runOne(*todo[i], g_children[w]);
        } catch (const std::exception& e) {
          outcomes[i] = {"failed", 1, 0};
        }
        std::lock_guard<std::mutex> lock(mu);
        progress.update(++done);
      }
    });
  for (auto& t : pool) t.join();
  progress.finish();
  sigaction(SIGINT, &oldInt, nullptr);
  sigaction(SIGTERM, &oldTerm, nullptr);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.interrupted = g_stop;

  CsvWriter csv(outDir / "batch.csv", {"id", "dataset", "method", "app", "status", "exit_status", "seconds"});
  for (size_t i = 0; i < todo.size(); ++i) {
    auto& o = outcomes[i];
    if (o.status.empty()) o.status = "not_started";
    res.ran += o.status == "ran";
    res.skipped += o.status == "skipped";
    res.failed += o.status == "failed";
    csv.rowText({csvField(todo[i]->id), csvField(todo[i]->dataset), csvField(todo[i]->method), todo[i]->app, o.status,
                 std::to_string(o.exitStatus), formatNumber(o.seconds)});
  }
  csv.commit();
  return res;
}

namespace {
std::vector<std::string> jobLines(const Manifest& m, const fs::path& outDir, const fs::path& selfExe) {
  std::vector<std::string> lines;
  for (const auto& r : m.runs) {
    if (runIsComplete(r)) continue;
    ensureDirectory(r.dir);
    writeFileAtomically(r.dir / "job.json", r.job().dump(2) + "\n");
    std::string cmd;
    if (r.writesRunLog) {
      for (const auto& a : r.argv) cmd += shellQuote(a) + " ";
      cmd += "> " + shellQuote((r.dir / "stdout.txt").string()) + " 2> " + shellQuote((r.dir / "stderr.txt").string());
    } else {
      cmd = shellQuote(fs::absolute(selfExe).string()) + " batch " + shellQuote(m.file.string()) + " -o " +
            shellQuote(fs::absolute(outDir).string()) + " --only " + shellQuote(r.id);
    }
    lines.push_back(cmd);
  }
  return lines;
}
}  // namespace

void writeJobsFile(const Manifest& m, const fs::path& outDir, const fs::path& selfExe, const fs::path& file) {
  std::string text;
  for (const auto& l : jobLines(m, outDir, selfExe)) text += l + "\n";
  writeFileAtomically(file, text);
}

void writeSlurmScript(const Manifest& m, const fs::path& outDir, const fs::path& selfExe, const fs::path& file) {
  const auto lines = jobLines(m, outDir, selfExe);
  std::string s = "#!/bin/bash\n# Slurm job array for manifest " + m.file.string() + " (" +
                  std::to_string(lines.size()) + " runs not complete yet). Submit: sbatch " + file.filename().string() +
                  "\n#SBATCH --job-name=amr-" + m.name + "\n#SBATCH --array=1-" + std::to_string(lines.size()) +
                  "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --output=" +
                  (fs::absolute(outDir) / "slurm-%A_%a.out").string() + "\nset -e\ncase \"$SLURM_ARRAY_TASK_ID\" in\n";
  for (size_t i = 0; i < lines.size(); ++i) s += "  " + std::to_string(i + 1) + ") " + lines[i] + " ;;\n";
  s += "  *) echo \"no task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\nesac\n";
  writeFileAtomically(file, s);
  fs::permissions(file, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
}

}  // namespace amr::eval
