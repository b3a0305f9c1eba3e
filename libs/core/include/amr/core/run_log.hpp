#pragma once
// The run-log format every app writes into its output directory (docs/formats.md):
//   run.json         tool, version, command line, configuration, inputs (path, size, sha256),
//                    start/end time, exit status, "complete", "metrics"
//   trajectory.tum   where there is a trajectory (see tum.hpp)
//   steps.csv        one row per step, at least columns t and step_ms (see csv.hpp)
//   *.png            pictures of the result
// run.json is written when the run ends; a run that fails writes it with "complete": false, the error and
// the exit status the app returns. The app's error path (app::guardedMain) owns that write: a RunLog destroyed
// by an escaping exception is handed over to it (RunLog::failAbandoned) instead of guessing the status.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace amr {

class RunLog {
 public:
  /// Creates `outDir` and records the start time. The most recent live RunLog is what
  /// app::guardedMain marks failed when an exception escapes the app's body.
  RunLog(std::string tool, int argc, const char* const* argv, std::filesystem::path outDir);
  ~RunLog();  ///< a RunLog destroyed without finish()/fail() is written as failed ("aborted")
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path path(const std::string& name) const { return dir_ / name; }

  nlohmann::json& config() { return doc_["config"]; }
  nlohmann::json& metrics() { return doc_["metrics"]; }
  /// Free-form extra sections (e.g. "warnings").
  nlohmann::json& section(const std::string& key) { return doc_[key]; }
  /// Records an input file: path, size, sha256. Throws BadInput if unreadable.
  void addInput(const std::filesystem::path& file);
  /// Records an output file name (relative to dir()).
  void addOutput(const std::string& name);
  void warn(const std::string& message);

  /// Writes run.json with "complete": true and the exit status.
  void finish(int exitStatus = 0);
  /// Writes run.json with "complete": false, the error and the exit status.
  void fail(const std::string& error, int exitStatus);
  bool finished() const { return finished_; }

  static RunLog* current();
  /// Writes every run log that an escaping exception destroyed before it was finished, with `error` and
  /// `exitStatus`; returns how many. Logs nobody claims are written at exit as "aborted", status 1.
  static int failAbandoned(const std::string& error, int exitStatus);

 private:
  void write(bool complete, int exitStatus);
  std::filesystem::path dir_;
  nlohmann::json doc_;
  bool finished_ = false;
  RunLog* previous_ = nullptr;
  int uncaughtAtStart_ = 0;
};

/// ISO-8601 UTC time with milliseconds, e.g. 2026-12-14T03:04:05.123Z.
std::string isoTimeNow();

}  // namespace amr
