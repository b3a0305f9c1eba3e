// amr-eval: trajectory (ATE/RPE) and landmark-map accuracy against ground truth.
#include <cstdio>
#include <iostream>

#include "amr/core/app.hpp"
#include "amr/core/atomic_file.hpp"
#include "amr/core/error.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/tum.hpp"
#include "amr/eval/landmark_metrics.hpp"
#include "amr/eval/trajectory_metrics.hpp"

using namespace amr;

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
