#pragma once
// Reports over many runs of any amr-* app: results.csv (one row per run), summary.csv (statistics per
// method, dataset and metric), report.md and a self-contained report.html with plots (amr/core/plot.hpp).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace amr::eval {

struct RunRecord {
  std::filesystem::path dir;
  std::string app, method, dataset, seed;  ///< method/dataset from job.json (batch), else derived
  nlohmann::json params = nlohmann::json::object();
  std::vector<std::string> sampleParams;  ///< parameters that are repetitions, not part of the variant
  std::string variant;  ///< method and its parameter values ("plan method=astar"): what tables and plots compare
  bool complete = false;
  int exitStatus = 0;
  std::string error;
  /// run.json "metrics" flattened: nested objects as a.b, arrays as a.0, booleans as 0/1.
  std::vector<std::pair<std::string, nlohmann::json>> metrics;
  const nlohmann::json* metric(const std::string& name) const;
};

/// Finds runs: each argument is a run directory (has run.json) or a folder searched recursively.
/// Throws BadInput when an argument does not exist, a run.json is not JSON, or no run is found.
std::vector<RunRecord> collectRuns(const std::vector<std::filesystem::path>& roots);

/// Flattens a JSON value into (name, scalar) pairs.
void flattenJson(const std::string& prefix, const nlohmann::json& v,
                 std::vector<std::pair<std::string, nlohmann::json>>& out);

struct Summary {
  size_t n = 0;
  double mean = 0, median = 0, std = 0, ciLo = 0, ciHi = 0;  ///< ci: Student-t 95 % interval of the mean
};
/// n, mean, median, sample standard deviation and the 95 % confidence interval of the mean
/// (mean ± t(0.975, n−1)·s/√n; NaN bounds for n < 2).
Summary summarize(std::vector<double> values);

struct ReportOptions {
  std::string title = "amr experiment report";
  bool plots = true;
};
/// Writes results.csv, summary.csv, report.md, report.html (and plots/*.png) into `outDir`.
void writeReport(const std::vector<RunRecord>& runs, const std::filesystem::path& outDir, const ReportOptions& options);

/// "host, CPU model, N cores" of this machine (for reports and docs/results.md).
std::string machineDescription();

}  // namespace amr::eval
