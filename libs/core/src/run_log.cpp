#include "amr/core/run_log.hpp"

#include <chrono>
#include <ctime>
#include <exception>
#include <iostream>

#include "amr/core/app.hpp"
#include "amr/core/atomic_file.hpp"
#include "amr/core/sha256.hpp"
#include "amr/core/version.hpp"

namespace amr {
namespace fs = std::filesystem;

namespace {
thread_local RunLog* g_current = nullptr;

void writeRunJson(const fs::path& dir, nlohmann::json& doc, bool complete, int exitStatus) {
  doc["end_time"] = isoTimeNow();
  doc["exit_status"] = exitStatus;
  doc["complete"] = complete;
  writeFileAtomically(dir / "run.json", doc.dump(2) + "\n");
}

void writeFailed(const fs::path& dir, nlohmann::json& doc, const std::string& error, int exitStatus) {
  doc["error"] = error;
  writeRunJson(dir, doc, false, exitStatus);
}

/// Run logs destroyed by an escaping exception, waiting for the error path to say how the run ended.
struct Abandoned {
  fs::path dir;
  nlohmann::json doc;
};
struct AbandonedLogs {
  std::vector<Abandoned> logs;
  ~AbandonedLogs() {  // nobody claimed them (the exception did not pass through app::guardedMain)
    for (auto& a : logs) {
      try {
        writeFailed(a.dir, a.doc, "aborted before completion", 1);
      } catch (...) {
      }
    }
  }
};
AbandonedLogs& abandoned() {
  static AbandonedLogs a;
  return a;
}
}  // namespace

std::string isoTimeNow() {
  const auto now = std::chrono::system_clock::now();
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
  return out;
}

RunLog::RunLog(std::string tool, int argc, const char* const* argv, fs::path outDir) : dir_(std::move(outDir)) {
  if (!app::checkOnly()) ensureDirectory(dir_);  // --check writes nothing
  doc_["tool"] = std::move(tool);
  doc_["version"] = version();
  nlohmann::json cmd = nlohmann::json::array();
  for (int i = 0; i < argc; ++i) cmd.push_back(argv[i]);
  doc_["command_line"] = cmd;
  doc_["config"] = nlohmann::json::object();
  doc_["inputs"] = nlohmann::json::array();
  doc_["outputs"] = nlohmann::json::array();
  doc_["start_time"] = isoTimeNow();
  doc_["metrics"] = nlohmann::json::object();
  previous_ = g_current;
  g_current = this;
  uncaughtAtStart_ = std::uncaught_exceptions();
}

RunLog::~RunLog() {
  if (!finished_) {
    if (std::uncaught_exceptions() > uncaughtAtStart_) {
      try {
        abandoned().logs.push_back({dir_, doc_});
      } catch (...) {
      }
    } else {
      try {
        fail("aborted before completion", 1);
      } catch (...) {
      }
    }
  }
  if (g_current == this) g_current = previous_;
}

RunLog* RunLog::current() { return g_current; }

int RunLog::failAbandoned(const std::string& error, int exitStatus) {
  auto& logs = abandoned().logs;
  const int n = int(logs.size());
  if (app::checkOnly()) logs.clear();
  for (auto& a : logs) {
    try {
      writeFailed(a.dir, a.doc, error, exitStatus);
    } catch (...) {
    }
  }
  logs.clear();
  return n;
}

void RunLog::addInput(const fs::path& file) {
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  nlohmann::json in;
  in["path"] = file.string();
  in["size"] = ec ? 0 : size;
  in["sha256"] = fs::is_regular_file(file) ? sha256File(file) : "";
  doc_["inputs"].push_back(in);
}

void RunLog::addOutput(const std::string& name) { doc_["outputs"].push_back(name); }

void RunLog::warn(const std::string& message) {
  doc_["warnings"].push_back(message);
  std::cerr << doc_["tool"].get<std::string>() << ": warning: " << message << "\n";
}

void RunLog::finish(int exitStatus) { write(true, exitStatus); }

void RunLog::fail(const std::string& error, int exitStatus) {
  finished_ = true;
  if (app::checkOnly()) return;
  writeFailed(dir_, doc_, error, exitStatus);
}

void RunLog::write(bool complete, int exitStatus) {
  finished_ = true;
  if (app::checkOnly()) return;
  writeRunJson(dir_, doc_, complete, exitStatus);
}

}  // namespace amr
