// amr-gait: humanoid gait generation: footsteps (to a goal, along a planned path or from a file) -> ZMP
// reference -> CoM on the linear inverted pendulum (Kajita preview control or IS-MPC) -> swing feet.
// 'gains' prints the preview-control gains as JSON.
#include <fstream>
#include <iostream>
#include <optional>

#include "amr/core/app.hpp"
#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"
#include "amr/core/run_log.hpp"
#include "amr/humanoid/footstep_planner.hpp"
#include "amr/humanoid/gait_output.hpp"
#include "amr/maps/map_io.hpp"

namespace fs = std::filesystem;
using namespace amr;
using namespace amr::humanoid;

namespace {

struct Options {
  std::string goal, start = "0,0,0", path, footsteps, map, push, urdf, outDir = "gait_out";
  GaitParams gait;
  GaitOptions run;
  bool noStability = false;
  int rawlogEvery = 0;
};

// The map a plan.json was planned on: --map, else the "map" of the run.json beside it (when it exists).
std::optional<maps::OccupancyGrid> mapFor(const Options& o, RunLog& log) {
  std::string file = o.map;
  if (file.empty() && !o.path.empty()) {
    const fs::path runJson = fs::path(o.path).parent_path() / "run.json";
    std::ifstream in(runJson);
    if (in) {
      try {
        nlohmann::json j;
        in >> j;
        if (j.contains("config") && j["config"].contains("map")) file = j["config"]["map"].get<std::string>();
      } catch (...) {
      }
      if (!file.empty() && !fs::exists(file)) {
        log.warn(runJson.string() + " names map '" + file + "', not found: top view without the map");
        file.clear();
      }
    }
  }
  if (file.empty()) return std::nullopt;
  log.addInput(file);
  return maps::loadMap(file);
}

int walk(Options& o, RunLog& log);

int runGaitApp(int argc, char** argv, Options& o, std::optional<RunLog>& logHolder) {
  const int sources = !o.goal.empty() + !o.path.empty() + !o.footsteps.empty();
  if (sources != 1) throw BadInput("give exactly one of --goal x,y,yaw, --path plan.json, --footsteps F.csv");
  if (!(o.gait.comHeight > 0)) throw BadInput("--com-height must be > 0 (got " + formatNumber(o.gait.comHeight) + ")");
  if (o.run.dt == 0) o.run.dt = o.run.method == "ismpc" ? 0.01 : 0.005;
  o.run.stability = !o.noStability;
  if (!o.push.empty()) {
    const auto v = app::parseNumbers(o.push, 3, "--push");
    o.run.push = Push{v[0], v[1], v[2]};
  }
  // The run log lives in main's frame, so an escaping error still finds it live: guardedMain writes it
  // failed with the error and the exit code (and the metrics set so far).
  logHolder.emplace("amr-gait", argc, argv, o.outDir);
  return walk(o, *logHolder);
}

int walk(Options& o, RunLog& log) {
  const GaitParams& g = o.gait;
  log.config() = {{"method", o.run.method},         {"dt", o.run.dt},
                  {"horizon", o.run.horizon},       {"com_height", g.comHeight},
                  {"step_length", g.stepLength},    {"step_width", g.stepWidth},
                  {"ss_time", g.ssTime},            {"ds_time", g.dsTime},
                  {"init_time", g.initTime},        {"end_time", g.endTime},
                  {"foot_length", g.footLength},    {"foot_width", g.footWidth},
                  {"step_height", g.stepHeight},    {"max_step_length", g.maxStepLength},
                  {"max_step_width", g.maxStepWidth}, {"max_rotation", g.maxRotation},
                  {"qe", o.run.qe},                 {"r", o.run.r},
                  {"beta", o.run.beta},             {"zmp_margin", o.run.zmpMargin},
                  {"stability", o.run.stability},   {"tail", o.run.tail},
                  {"push", o.push},                 {"goal", o.goal},
                  {"start", o.start},               {"path", o.path},
                  {"footsteps", o.footsteps},       {"map", o.map},
                  {"urdf", o.urdf}};
  FootstepPlan plan;
  if (!o.goal.empty()) {
    const auto gv = app::parseNumbers(o.goal, 3, "--goal");
    const auto sv = app::parseNumbers(o.start, 3, "--start");
    plan = planToGoal({sv[0], sv[1], sv[2]}, {gv[0], gv[1], gv[2]}, g);
  } else if (!o.path.empty()) {
    log.addInput(o.path);
    plan = planAlongPath(readPlanJson(o.path), g, o.path);
  } else {
    log.addInput(o.footsteps);
    plan = readFootstepsCsv(o.footsteps, g);
  }
  const auto map = mapFor(o, log);
  std::unique_ptr<BipedModel> model;
  if (!o.urdf.empty()) {
    log.addInput(o.urdf);
    model = std::make_unique<BipedModel>(o.urdf);
  }
  if (app::stopAfterCheck("amr-gait")) return kExitOk;
  const GaitResult res = runGait(plan, o.run);
  log.metrics() = gaitMetrics(plan, res);
  if (res.diverged)
    throw NoSolution("the CoM diverged (|c - z| > " + formatNumber(o.run.divergence) + " m) at t=" +
                     formatNumber(res.divergedAt) + " s");
  writeStepsCsv(plan, res, log.path("steps.csv"));
  writeFootstepsCsv(plan, log.path("footsteps.csv"));
  writeComTum(plan, res, log.path("com.tum"));
  const int every = o.rawlogEvery > 0 ? o.rawlogEvery : std::max(1, int(std::lround(0.02 / o.run.dt)));
  writeComRawlog(plan, res, log.path("com.rawlog"), every);
  drawTopView(plan, res, map ? &*map : nullptr, log.path("gait.png"));
  drawTimePlot(res, log.path("gait_time.png"));
  if (model) {
    const IkResult ik = solveIk(*model, plan, res);
    writeJointsCsv(*model, ik, log.path("joints.csv"));
    log.addOutput("joints.csv");
    log.metrics()["ik_max_com_error_m"] = ik.maxComError;
    log.metrics()["ik_max_foot_error_m"] = ik.maxFootError;
    log.metrics()["ik_limit_clamped_samples"] = ik.limitClamps;
    log.metrics()["ik_iterations_mean"] = ik.meanIterations;
    if (ik.maxComError > 1e-3 || ik.maxFootError > 1e-3)
      log.warn("inverse kinematics left a residual above 1 mm (CoM " + formatNumber(ik.maxComError) + " m, feet " +
               formatNumber(ik.maxFootError) + " m): the gait is out of the robot's reach");
  }
  for (const char* f : {"steps.csv", "footsteps.csv", "com.tum", "com.rawlog", "gait.png", "gait_time.png"})
    log.addOutput(f);
  const auto& m = log.metrics();
  if (m["min_zmp_margin_m"].get<double>() < 0)
    log.warn("the ZMP leaves the support polygon (min margin " + formatNumber(m["min_zmp_margin_m"].get<double>()) + " m at t=" +
             formatNumber(m["min_zmp_margin_t"].get<double>()) + " s)");
  if (res.infeasibleSteps > 0)
    log.warn(std::to_string(res.infeasibleSteps) + " IS-MPC steps had no feasible QP (stability constraint relaxed)");
  std::cout << o.run.method << ": " << plan.stepCount() << " steps, " << formatNumber(plan.duration())
            << " s, min ZMP margin " << m["min_zmp_margin_m"].get<double>() * 1000 << " mm, ZMP tracking max "
            << m["zmp_tracking_max_m"].get<double>() * 1000 << " mm, solve " << m["solve_ms_mean"].get<double>()
            << " ms mean -> " << o.outDir << "\n";
  log.finish(kExitOk);
  return kExitOk;
}

}  // namespace

// An option that shows its default in --help.
template <typename T>
void opt(CLI::App& app, const std::string& name, T& value, const std::string& help) {
  app.add_option(name, value, help)->capture_default_str();
}

int main(int argc, char** argv) {
  CLI::App app{"amr-gait: humanoid gait generation: footsteps -> ZMP reference -> CoM by the linear inverted "
               "pendulum (Kajita preview control or IS-MPC) -> swing feet; 'gains' prints preview gains",
               "amr-gait"};
  app::setupApp(app);
  app::addCheckFlag(app);
  Options o;
  std::optional<RunLog> logHolder;
  GaitParams& g = o.gait;
  GaitOptions& r = o.run;
  r.dt = 0;
  app.add_option("--goal", o.goal, "walk to the goal pose x,y,yaw (m, m, rad)");
  opt(app, "--start", o.start, "start pose x,y,yaw for --goal");
  app.add_option("--path", o.path, "walk along the path of amr-plan's plan.json");
  app.add_option("--footsteps", o.footsteps, "footstep file: CSV with t_start,foot,x,y,yaw (first rows t_start 0: stance)");
  app.add_option("--map", o.map, "map under the top view (default: the map of the plan's run.json)");
  opt(app, "--method", r.method, "preview | ismpc");
  app.add_option("--dt", r.dt, "control sampling time (s); default 0.005 preview, 0.01 ismpc");
  opt(app, "--horizon", r.horizon, "preview length / MPC horizon (s)");
  opt(app, "--com-height", g.comHeight, "CoM height h (m)");
  opt(app, "--step-length", g.stepLength, "nominal step length L (m)");
  opt(app, "--step-width", g.stepWidth, "lateral distance of the foot centres (m)");
  opt(app, "--ss-time", g.ssTime, "single-support time (s)");
  opt(app, "--ds-time", g.dsTime, "double-support time (s)");
  opt(app, "--init-time", g.initTime, "initial double support (s)");
  opt(app, "--end-time", g.endTime, "final double support (s)");
  opt(app, "--foot-length", g.footLength, "sole length (m)");
  opt(app, "--foot-width", g.footWidth, "sole width (m)");
  opt(app, "--step-height", g.stepHeight, "swing-foot apex (m)");
  opt(app, "--max-step-length", g.maxStepLength, "step limit along the stance foot (m)");
  opt(app, "--max-step-width", g.maxStepWidth, "step limit across the stance foot (m)");
  opt(app, "--max-rotation", g.maxRotation, "rotation limit per step (rad)");
  opt(app, "--lookahead", g.lookahead, "path heading look-ahead (m)");
  opt(app, "--qe", r.qe, "preview: weight of the ZMP error");
  opt(app, "--r", r.r, "preview: weight of the jerk");
  opt(app, "--beta", r.beta, "IS-MPC: weight of the ZMP's distance to the box centre");
  opt(app, "--zmp-margin", r.zmpMargin, "IS-MPC: ZMP box = sole shrunk by this (m)");
  app.add_flag("--no-stability", o.noStability, "IS-MPC without the stability constraint (plain MPC)");
  opt(app, "--tail", r.tail, "IS-MPC tail: anticipative | truncated");
  app.add_option("--push", o.push, "CoM velocity push t,vx,vy (s, m/s, m/s)");
  app.add_option("--urdf", o.urdf, "12-DoF biped URDF (e.g. datasets/biped12.urdf): joints.csv by inverse kinematics");
  app.add_option("--rawlog-every", o.rawlogEvery, "samples per com.rawlog step (default: 20 ms)");
  opt(app, "-o,--output", o.outDir, "output directory");

  CLI::App* gains = app.add_subcommand("gains", "print the preview-control gains as JSON (Gi, Gx[3], Gd[])");
  double gdt = 0.005, gh = 0.814, gqe = 1, gr = 1e-6, gpre = 1.6, gg = 9.81;
  opt(*gains, "--dt", gdt, "sampling time (s)");
  opt(*gains, "--com-height", gh, "CoM height (m)");
  opt(*gains, "--qe", gqe, "weight of the ZMP error");
  opt(*gains, "--r", gr, "weight of the jerk");
  opt(*gains, "--preview", gpre, "preview length (s)");
  opt(*gains, "--gravity", gg, "g (m/s^2)");
  return app::guardedMain(app, argc, argv, [&] {
    if (gains->parsed()) {
      const PreviewGains pg = previewGains(gdt, gh, gg, gqe, gr, gpre);
      const nlohmann::json j = {{"Gi", pg.Gi},
                                {"Gx", {pg.Gx(0), pg.Gx(1), pg.Gx(2)}},
                                {"Gd", pg.Gd},
                                {"convention", "u(k) = -Gi sum e - Gx x(k) + sum_j Gd(j) p_ref(k+j)"},
                                {"riccati_iterations", pg.riccatiIterations}};
      std::cout << j.dump() << "\n";
      return int(kExitOk);
    }
    return runGaitApp(argc, argv, o, logHolder);
  });
}
