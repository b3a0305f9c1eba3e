#include "amr/core/run_log.hpp"

#include <chrono>
#include <ctime>
#include <iostream>

#include "amr/core/atomic_file.hpp"
#include "amr/core/sha256.hpp"
#include "amr/core/version.hpp"

namespace amr {
namespace fs = std::filesystem;

namespace {
thread_local RunLog* g_current = nullptr;
}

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
  ensureDirectory(dir_);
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
}

RunLog::~RunLog() {
  if (!finished_) {
    try {
      fail("aborted before completion", 1);
    } catch (...) {
    }
  }
  if (g_current == this) g_current = previous_;
}

RunLog* RunLog::current() { return g_current; }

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
  doc_["error"] = error;
  write(false, exitStatus);
}

void RunLog::write(bool complete, int exitStatus) {
  doc_["end_time"] = isoTimeNow();
  doc_["exit_status"] = exitStatus;
  doc_["complete"] = complete;
  finished_ = true;
  writeFileAtomically(dir_ / "run.json", doc_.dump(2) + "\n");
}

}  // namespace amr
