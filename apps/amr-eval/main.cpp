// amr-eval: trajectory (ATE/RPE) and landmark-map accuracy against ground truth; batch experiments and reports.
#include <algorithm>
#include <cstdio>
#include <map>
#include <iostream>

#include "amr/core/app.hpp"
#include "amr/core/atomic_file.hpp"
#include "amr/core/error.hpp"
#include "amr/core/landmark.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/tum.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/consistency.hpp"
#include "amr/eval/experiment.hpp"
#include "amr/eval/landmark_metrics.hpp"
#include "amr/eval/report.hpp"
#include "amr/eval/trajectory_metrics.hpp"

using namespace amr;

namespace {
/// Covariances by timestamp from a CSV with a header naming t and the six entries.
std::map<double, Eigen::Matrix3d> readCovarianceCsv(const std::string& file, const std::string& columns) {
  const auto table = CsvTable::read(file);
  const auto want = splitCsvLine(columns);
  if (want.size() != 6) throw BadInput("--cov-columns: need 6 names, got '" + columns + "'");
  const size_t ct = table.requireColumn("t");
  size_t ci[6];
  for (int k = 0; k < 6; ++k) ci[k] = table.requireColumn(want[size_t(k)]);
  std::map<double, Eigen::Matrix3d> out;
  for (size_t r = 0; r < table.rows(); ++r) {
    double v[6];
    for (int k = 0; k < 6; ++k) v[k] = table.number(r, ci[k]);
    Eigen::Matrix3d C;
    C << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
    out[table.number(r, ct)] = C;
  }
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Accuracy of trajectories (ATE, RPE) and landmark maps against ground truth; batch experiments and reports"};
  app.name("amr-eval");
  app::setupApp(app);
  app.require_subcommand(1);
  std::string est, gt, align = "se2", outDir, deltaUnit = "m", ids = "auto";
  eval::TrajectoryOptions to;
  eval::LandmarkOptions lo;

  auto* traj = app.add_subcommand("traj", "ATE and RPE of a TUM trajectory against a TUM ground truth");
  traj->add_option("--est", est, "Estimated trajectory (TUM)")->required();
  traj->add_option("--gt", gt, "Ground-truth trajectory (TUM)")->required();
  traj->add_option("--align", align, "se2 (Umeyama rigid alignment) or none")->capture_default_str();
  traj->add_option("--delta", to.rpeDelta, "RPE step")->capture_default_str();
  traj->add_option("--delta-unit", deltaUnit, "m (metres travelled) or frames")->capture_default_str();
  traj->add_option("--max-dt", to.maxDt, "Timestamp association tolerance (s)")->capture_default_str();
  traj->add_option("-o,--output", outDir, "Output directory (metrics.json, trajectory.png, run.json)");

  auto* lmk = app.add_subcommand("landmarks", "RMSE of a landmark map (CSV id,x,y) against the surveyed one");
  lmk->add_option("--est", est, "Estimated landmarks CSV")->required();
  lmk->add_option("--gt", gt, "Ground-truth landmarks CSV")->required();
  lmk->add_option("--align", align, "se2, sim2 (rigid and a scale, known ids: the map's shape without its scale) or none")
      ->capture_default_str();
  lmk->add_option("--ids", ids, "auto | known | unknown (unknown: nearest neighbour after alignment)")
      ->capture_default_str();
  lmk->add_option("--gate", lo.gate, "Largest nearest-neighbour match distance (m)")->capture_default_str();
  lmk->add_option("--cutoff", lo.ospaCutoff, "OSPA cut-off c (m): an error is counted up to c, a landmark left over as c")
      ->capture_default_str();
  std::string pathEst, pathGt;
  lmk->add_option("--traj", pathEst, "Align the map by this path's ATE alignment (TUM; with --gt-traj) instead of its own");
  lmk->add_option("--gt-traj", pathGt, "Ground-truth path (TUM) for --traj");
  lmk->add_option("--max-dt", to.maxDt, "--traj: timestamp association tolerance (s)")->capture_default_str();
  lmk->add_option("-o,--output", outDir, "Output directory (metrics.json, run.json)");

  std::string covFile, covCols = "cov_xx,cov_xy,cov_xyaw,cov_yy,cov_yyaw,cov_yawyaw";
  double alpha = 0.05;
  auto* nees = app.add_subcommand("nees", "NEES of a pose estimate with logged covariances, with chi-square bounds");
  nees->add_option("--est", est, "Estimated trajectory (TUM)")->required();
  nees->add_option("--cov", covFile, "CSV with a header: column t and the 6 covariance entries")->required();
  nees->add_option("--gt", gt, "Ground-truth trajectory (TUM)")->required();
  nees->add_option("--cov-columns", covCols, "Names of the xx,xy,xyaw,yy,yyaw,yawyaw columns")->capture_default_str();
  nees->add_option("--alpha", alpha, "Two-sided significance of the bounds")->capture_default_str();
  nees->add_option("--max-dt", to.maxDt, "Timestamp association tolerance (s)")->capture_default_str();
  nees->add_option("-o,--output", outDir, "Output directory (metrics.json, nees.csv, run.json)");

  std::string manifestFile, emitJobs, emitSlurm, title = "amr experiment report";
  std::vector<std::string> only, runDirs;
  int jobs = 1;
  bool dryRun = false, noPlots = false;
  auto* batch = app.add_subcommand("batch", "Run a manifest of experiments (datasets x methods x parameters x seeds)");
  batch->add_option("manifest", manifestFile, "Manifest (YAML, see docs/eval.md)")->required();
  batch->add_option("-o,--output", outDir, "Output directory: runs/ID/ per run, batch.csv")->required();
  batch->add_option("-j,--jobs", jobs, "Runs in parallel")->capture_default_str()->check(CLI::PositiveNumber);
  batch->add_option("--only", only, "Run only these run ids");
  batch->add_option("--emit-jobs", emitJobs, "Write one shell command per run not yet complete (GNU parallel) and stop");
  batch->add_option("--emit-slurm", emitSlurm, "Write a Slurm job-array script of the same commands and stop");
  batch->add_flag("--dry-run", dryRun, "Validate, print the runs and their state, run nothing");
  bool skipCheck = false;
  batch->add_flag("--skip-check", skipCheck,
                  "Do not run each amr command with --check first (bad values then fail their runs one by one)");

  auto* report = app.add_subcommand("report", "Tables and plots over run directories (results.csv, summary.csv, report.md/html)");
  report->add_option("runs", runDirs, "Run directories or folders holding them (searched recursively)")->required();
  report->add_option("-o,--output", outDir, "Output directory")->required();
  report->add_option("--title", title, "Report title")->capture_default_str();
  report->add_flag("--no-plots", noPlots, "Tables only");

  return app::guardedMain(app, argc, argv, [&]() {
    if (batch->parsed()) {
      auto m = eval::loadManifest(manifestFile, outDir, argv[0]);
      if (!skipCheck) eval::checkRuns(m, only);
      if (!only.empty() && (!emitJobs.empty() || !emitSlurm.empty() || dryRun)) {
        for (const auto& id : only)
          if (std::none_of(m.runs.begin(), m.runs.end(), [&](const eval::RunSpec& r) { return r.id == id; }))
            throwBadInput(manifestFile, "--only: no run with id '" + id + "'");
        m.runs.erase(std::remove_if(m.runs.begin(), m.runs.end(),
                                    [&](const eval::RunSpec& r) {
                                      return std::find(only.begin(), only.end(), r.id) == only.end();
                                    }),
                     m.runs.end());
      }
      if (!emitJobs.empty() || !emitSlurm.empty()) {
        if (!emitJobs.empty()) eval::writeJobsFile(m, outDir, argv[0], emitJobs);
        if (!emitSlurm.empty()) eval::writeSlurmScript(m, outDir, argv[0], emitSlurm);
        size_t todo = 0;
        for (const auto& r : m.runs) todo += !eval::runIsComplete(r);
        std::printf("%zu runs in the manifest, %zu not complete written to %s\n", m.runs.size(), todo,
                    (emitJobs.empty() ? emitSlurm : emitJobs).c_str());
        return 0;
      }
      if (dryRun) {
        for (const auto& r : m.runs) {
          std::printf("%s\t%s\t", r.id.c_str(), eval::runIsComplete(r) ? "complete" : "to run");
          for (const auto& a : r.argv) std::printf("%s ", eval::shellQuote(a).c_str());
          std::printf("\n");
        }
        return 0;
      }
      eval::BatchOptions bo;
      bo.jobs = jobs;
      bo.only = only;
      const auto res = eval::runBatch(m, outDir, bo);
      std::printf("%s: %zu runs: %zu ran, %zu already complete, %zu failed%s in %.1f s -> %s\n", m.name.c_str(),
                  res.total, res.ran, res.skipped, res.failed, res.interrupted ? " (interrupted)" : "", res.seconds,
                  (std::filesystem::path(outDir) / "batch.csv").c_str());
      if (res.interrupted) return 130;
      return 0;  // failed runs are recorded in batch.csv and their run.json, not fatal
    }
    if (report->parsed()) {
      std::vector<std::filesystem::path> roots(runDirs.begin(), runDirs.end());
      const auto runs = eval::collectRuns(roots);
      RunLog run("amr-eval", argc, argv, outDir);
      eval::ReportOptions ro;
      ro.title = title;
      ro.plots = !noPlots;
      eval::writeReport(runs, outDir, ro);
      size_t complete = 0;
      for (const auto& r : runs) complete += r.complete;
      for (const char* f : {"results.csv", "summary.csv", "report.md", "report.html"}) run.addOutput(f);
      run.config() = {{"mode", "report"}, {"title", title}, {"plots", !noPlots}};
      run.metrics() = {{"runs", runs.size()}, {"complete", complete}};
      run.finish(0);
      std::printf("%zu runs (%zu complete) -> %s/report.html\n", runs.size(), complete, outDir.c_str());
      return 0;
    }
    if (outDir.empty()) outDir = "eval_out";
    RunLog run("amr-eval", argc, argv, outDir);
    run.addInput(est);
    run.addInput(gt);
    nlohmann::json metrics;
    if (traj->parsed()) {
      to.align = eval::parseAlignment(align);
      if (deltaUnit != "m" && deltaUnit != "frames") throw BadInput("--delta-unit: '" + deltaUnit + "' is not m|frames");
      to.rpeInFrames = deltaUnit == "frames";
      if (!(to.rpeDelta > 0)) throw BadInput("--delta must be > 0");
      const auto E = readTum(est), G = readTum(gt);
      if (E.empty()) throwBadInput(est, "no poses");
      if (G.empty()) throwBadInput(gt, "no poses");
      const auto m = eval::evaluateTrajectory(E, G, to);
      metrics = {{"ate_rmse", m.ateRmse},         {"ate_mean", m.ateMean},
                 {"ate_median", m.ateMedian},     {"ate_max", m.ateMax},
                 {"rpe_trans_rmse", m.rpeTransRmse}, {"rpe_rot_rmse_deg", m.rpeRotRmseDeg},
                 {"rpe_pairs", m.rpePairs},       {"matched", m.matched},
                 {"alignment", {m.alignment.x, m.alignment.y, m.alignment.yaw}}};
      run.config() = {{"mode", "traj"}, {"align", align}, {"delta", to.rpeDelta}, {"delta_unit", deltaUnit},
                      {"max_dt", to.maxDt}};
      eval::plotTrajectories(m, run.path("trajectory.png"), std::filesystem::path(est).filename().string());
      run.addOutput("trajectory.png");
      std::printf("ATE rmse %.4f m (mean %.4f, median %.4f, max %.4f)  RPE %.4f m / %.3f deg  matched %zu of %zu\n",
                  m.ateRmse, m.ateMean, m.ateMedian, m.ateMax, m.rpeTransRmse, m.rpeRotRmseDeg, m.matched, E.size());
    } else if (nees->parsed()) {
      run.addInput(covFile);
      const auto E = readTum(est), G = readTum(gt);
      const auto cov = readCovarianceCsv(covFile, covCols);
      const auto pairs = eval::associateByTime(E, G, to.maxDt);
      CsvWriter out(run.path("nees.csv"), {"t", "nees"});
      std::vector<double> values;
      for (auto [e, g] : pairs) {
        // The covariance row nearest in time (within --max-dt).
        auto it = cov.lower_bound(E[e].t);
        if (it == cov.end() || (it != cov.begin() && E[e].t - std::prev(it)->first < it->first - E[e].t)) {
          if (it == cov.begin()) continue;
          --it;
        }
        if (std::abs(it->first - E[e].t) > to.maxDt) continue;
        const double v = amr::poseNees(E[e].pose, G[g].pose, it->second);
        values.push_back(v);
        out.row({E[e].t, v});
      }
      out.commit();
      run.addOutput("nees.csv");
      if (values.empty()) throw BadInput("no estimate has both a ground-truth pose and a covariance row");
      const auto s = amr::summarizeConsistency(values, 3, alpha);
      const auto [lo1, hi1] = amr::chi2Interval(3, alpha);
      metrics = {{"nees_mean", s.meanValue}, {"band_lo", s.bandLo}, {"band_hi", s.bandHi},
                 {"mean_inside_band", s.averageInside}, {"fraction_inside_interval", s.fractionInside},
                 {"interval_lo", lo1}, {"interval_hi", hi1}, {"samples", s.samples}, {"dof", 3}};
      run.config() = {{"mode", "nees"}, {"alpha", alpha}, {"cov_columns", covCols}, {"max_dt", to.maxDt}};
      std::printf("NEES mean %.3f (band [%.3f, %.3f] for %zu samples: %s), %.1f %% of values in [%.3f, %.3f]\n",
                  s.meanValue, s.bandLo, s.bandHi, s.samples, s.averageInside ? "consistent" : "INCONSISTENT",
                  100 * s.fractionInside, lo1, hi1);
    } else {
      if (align != "se2" && align != "sim2" && align != "none")
        throw BadInput("--align: '" + align + "' is not one of se2, sim2, none");
      lo.withScale = align == "sim2";
      lo.align = lo.withScale ? eval::Alignment::SE2 : eval::parseAlignment(align);
      const auto E = amr::readLandmarksCsv(est), G = amr::readLandmarksCsv(gt);
      if (ids == "known") {
        lo.useIds = true;
      } else if (ids == "unknown") {
        lo.useIds = false;
      } else if (ids == "auto") {
        // Ids are usable when the estimate's ids are non-negative and some appear in the truth.
        size_t common = 0;
        for (const auto& e : E)
          for (const auto& g : G) common += e.id >= 0 && e.id == g.id;
        lo.useIds = common > 0;
      } else {
        throw BadInput("--ids: '" + ids + "' is not auto|known|unknown");
      }
      if (lo.withScale && !lo.useIds) throw BadInput("--align sim2 needs landmark ids that the truth shares (--ids known)");
      if (pathEst.empty() != pathGt.empty()) throw BadInput("--traj and --gt-traj go together");
      if (!pathEst.empty()) {
        if (lo.withScale || align == "none") throw BadInput("--traj aligns the map rigidly: it takes --align se2");
        lo.transform = eval::evaluateTrajectory(readTum(pathEst), readTum(pathGt), to).alignment;
      }
      const auto m = eval::evaluateLandmarks(E, G, lo);
      metrics = {{"rmse", m.rmse},       {"mean", m.mean},         {"max", m.max},
                 {"matched", m.matched}, {"missing", m.missing},   {"spurious", m.spurious},
                 {"ids_used", lo.useIds}, {"alignment", {m.alignment.x, m.alignment.y, m.alignment.yaw}},
                 {"scale", m.scale}, {"ospa", m.ospa.ospa}, {"ospa_localisation", m.ospa.localisation},
                 {"ospa_cardinality", m.ospa.cardinality}, {"within_cutoff", m.ospa.within},
                 {"rmse_within_cutoff", m.ospa.withinRmse}};
      run.config() = {{"mode", "landmarks"}, {"align", pathEst.empty() ? align : "path"}, {"ids", ids},
                      {"gate", lo.gate},    {"ospa_cutoff", lo.ospaCutoff}};
      std::printf("landmark RMSE %.4f m (mean %.4f, max %.4f)  matched %zu, missing %zu, spurious %zu%s; OSPA %.4f m "
                  "(c %.2f m: localisation %.4f, cardinality %.4f)\n",
                  m.rmse, m.mean, m.max, m.matched, m.missing, m.spurious, lo.useIds ? "" : " (nearest neighbour)",
                  m.ospa.ospa, lo.ospaCutoff, m.ospa.localisation, m.ospa.cardinality);
    }
    writeFileAtomically(run.path("metrics.json"), metrics.dump(2) + "\n");
    run.addOutput("metrics.json");
    run.metrics() = metrics;
    run.finish(0);
    return 0;
  });
}
