// amr-eval: trajectory (ATE/RPE) and landmark-map accuracy against ground truth.
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <iostream>

#include "amr/core/app.hpp"
#include "amr/core/atomic_file.hpp"
#include "amr/core/error.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/tum.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/consistency.hpp"
#include "amr/eval/landmark_metrics.hpp"
#include "amr/eval/trajectory_metrics.hpp"

using namespace amr;

namespace {
/// Covariances by timestamp from a CSV with a header naming t and the six entries.
std::map<double, Eigen::Matrix3d> readCovarianceCsv(const std::string& file, const std::string& columns) {
  std::ifstream in(file);
  if (!in) throwBadInput(file, "cannot open covariance CSV");
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  std::string line;
  if (!std::getline(in, line)) throwBadInput(file, 1, "empty file, expected a header");
  const auto head = split(line);
  const auto want = split(columns);
  if (want.size() != 6) throw BadInput("--cov-columns: need 6 names, got '" + columns + "'");
  auto col = [&](const std::string& n) {
    for (size_t i = 0; i < head.size(); ++i)
      if (head[i] == n) return i;
    throwBadInput(file, 1, "no column '" + n + "' in the header");
  };
  const size_t ct = col("t");
  size_t ci[6];
  for (int k = 0; k < 6; ++k) ci[k] = col(want[size_t(k)]);
  std::map<double, Eigen::Matrix3d> out;
  long n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const auto f = split(line);
    if (f.size() != head.size())
      throwBadInput(file, n, "has " + std::to_string(f.size()) + " fields, the header " + std::to_string(head.size()));
    double v[7];
    try {
      v[0] = std::stod(f[ct]);
      for (int k = 0; k < 6; ++k) v[k + 1] = std::stod(f[ci[k]]);
    } catch (...) {
      throwBadInput(file, n, "not a number");
    }
    Eigen::Matrix3d C;
    C << v[1], v[2], v[3], v[2], v[4], v[5], v[3], v[5], v[6];
    out[v[0]] = C;
  }
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Accuracy of trajectories (ATE, RPE) and landmark maps against ground truth"};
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
  lmk->add_option("--align", align, "se2 or none")->capture_default_str();
  lmk->add_option("--ids", ids, "auto | known | unknown (unknown: nearest neighbour after alignment)")
      ->capture_default_str();
  lmk->add_option("--gate", lo.gate, "Largest nearest-neighbour match distance (m)")->capture_default_str();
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

  return app::guardedMain(app, argc, argv, [&]() {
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
      lo.align = eval::parseAlignment(align);
      const auto E = io::readLandmarksCsv(est), G = io::readLandmarksCsv(gt);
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
      const auto m = eval::evaluateLandmarks(E, G, lo);
      metrics = {{"rmse", m.rmse},       {"mean", m.mean},         {"max", m.max},
                 {"matched", m.matched}, {"missing", m.missing},   {"spurious", m.spurious},
                 {"ids_used", lo.useIds}, {"alignment", {m.alignment.x, m.alignment.y, m.alignment.yaw}}};
      run.config() = {{"mode", "landmarks"}, {"align", align}, {"ids", ids}, {"gate", lo.gate}};
      std::printf("landmark RMSE %.4f m (mean %.4f, max %.4f)  matched %zu, missing %zu, spurious %zu%s\n", m.rmse,
                  m.mean, m.max, m.matched, m.missing, m.spurious, lo.useIds ? "" : " (nearest neighbour)");
    }
    writeFileAtomically(run.path("metrics.json"), metrics.dump(2) + "\n");
    run.addOutput("metrics.json");
    run.metrics() = metrics;
    run.finish(0);
    return 0;
  });
}
