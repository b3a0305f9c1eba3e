#pragma once
// Batch experiments: a YAML manifest expands into runs (datasets x methods x parameter values x seeds),
// each one command of an amr-* app (or of a peer tool) writing into its own run directory.
// See docs/eval.md for the manifest format.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace amr::eval {

struct RunSpec {
  std::string id;       ///< unique, file-name safe: dataset.method[.param=value...][.sSEED]
  std::string dataset, method, app;
  std::vector<std::string> argv;  ///< argv[0] is the resolved executable
  nlohmann::json params = nlohmann::json::object();  ///< parameter name (without dashes) -> value
  std::vector<std::string> sampleParams;  ///< parameters that are repetitions (manifest `samples:`), not variants
  std::optional<long> seed;
  std::filesystem::path dir;  ///< run directory
  bool writesRunLog = true;   ///< amr-* apps write run.json themselves; for other tools the batch does
  /// job.json: what the report needs to group the run (method, dataset, params, seed, command).
  nlohmann::json job() const;
};

struct Manifest {
  std::filesystem::path file;
  std::string name;
  std::vector<RunSpec> runs;
};

/// Reads, expands and validates a manifest; the runs go into `outDir`/runs/ID. Throws BadInput naming the
/// manifest and the problem (unknown app, missing dataset file, an option the app's --help does not list,
/// an unknown {placeholder}) before anything runs. `selfExe` is amr-eval's own path: apps are looked up in
/// the manifest's `bin` folders, then beside it, then on PATH.
Manifest loadManifest(const std::filesystem::path& file, const std::filesystem::path& outDir,
                      const std::filesystem::path& selfExe);

/// Runs every amr-* command of the manifest (those in `only`, when given) that is not complete yet once with the
/// app's --check (parallel; nothing is written): a value the app rejects (exit 2) throws BadInput naming the
/// manifest, the method, the dataset, the run and the app's message. Apps without --check are not run.
void checkRuns(const Manifest& manifest, const std::vector<std::string>& only = {});

/// True when `dir`/run.json says complete and was made by the same command (job.json).
bool runIsComplete(const RunSpec& run);

struct BatchOptions {
  int jobs = 1;
  std::vector<std::string> only;  ///< run just these ids (empty: all)
};
struct BatchResult {
  size_t total = 0, ran = 0, skipped = 0, failed = 0;
  bool interrupted = false;
  double seconds = 0;
};

/// Runs what is not complete yet on `jobs` processes (progress bar on a TTY), stdout/stderr of each into
/// its run directory; a failing run is recorded (run.json complete false, batch.csv), not fatal. SIGINT /
/// SIGTERM stop the running commands and leave the finished ones for the next call. Writes `outDir`/batch.csv.
BatchResult runBatch(const Manifest& manifest, const std::filesystem::path& outDir, const BatchOptions& options);

/// Shell-quotes one word ('...' when needed).
std::string shellQuote(const std::string& word);
/// One shell command per run (those not complete): the app's own command for amr-* apps, else
/// `amr-eval batch MANIFEST -o OUT --only ID`. Writes each run's job.json so `report` can group them.
void writeJobsFile(const Manifest& manifest, const std::filesystem::path& outDir, const std::filesystem::path& selfExe,
                   const std::filesystem::path& file);
/// A Slurm job array script running line $SLURM_ARRAY_TASK_ID of the same commands.
void writeSlurmScript(const Manifest& manifest, const std::filesystem::path& outDir,
                      const std::filesystem::path& selfExe, const std::filesystem::path& file);

}  // namespace amr::eval
