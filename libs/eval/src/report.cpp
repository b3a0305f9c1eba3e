// Experiment reports over run directories of any amr-* app: tables (CSV, Markdown, HTML) and plots.
// 95 % interval of the mean: Student t (Boost.Math), mean ± t(0.975, n−1) s/√n.
#include "amr/eval/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>

#include <boost/math/distributions/students_t.hpp>

#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/plot.hpp"

namespace amr::eval {
namespace fs = std::filesystem;

const nlohmann::json* RunRecord::metric(const std::string& name) const {
  for (const auto& [k, v] : metrics)
    if (k == name) return &v;
  return nullptr;
}

void flattenJson(const std::string& prefix, const nlohmann::json& v, std::vector<std::pair<std::string, nlohmann::json>>& out) {
  if (v.is_object()) {
    for (const auto& [k, x] : v.items()) flattenJson(prefix.empty() ? k : prefix + "." + k, x, out);
  } else if (v.is_array()) {
    for (size_t i = 0; i < v.size(); ++i) flattenJson(prefix + "." + std::to_string(i), v[i], out);
  } else if (v.is_boolean()) {
    out.emplace_back(prefix, v.get<bool>() ? 1 : 0);
  } else {
    out.emplace_back(prefix, v);
  }
}

namespace {

/// A run's JSON file: an object, or BadInput naming the file.
nlohmann::json readJsonFile(const fs::path& p) {
  std::ifstream in(p);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throwBadInput(p.string(), std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throwBadInput(p.string(), "not a JSON object");
  return j;
}

RunRecord loadRunFields(const fs::path& dir);

/// A field of the wrong type (a number where a string or object belongs) is bad input, not a crash.
RunRecord loadRun(const fs::path& dir) {
  try {
    return loadRunFields(dir);
  } catch (const nlohmann::json::exception& e) {
    throwBadInput(dir.string(), std::string("run.json / job.json has a field of the wrong type: ") + e.what());
  }
}

RunRecord loadRunFields(const fs::path& dir) {
  const auto rj = readJsonFile(dir / "run.json");
  RunRecord r;
  r.dir = dir;
  r.app = rj.value("tool", std::string("?"));
  r.complete = rj.value("complete", false);
  r.exitStatus = rj.value("exit_status", r.complete ? 0 : 1);
  r.error = rj.value("error", std::string());
  if (rj.contains("metrics")) flattenJson("", rj["metrics"], r.metrics);
  // The batch's measure of the command (wall, user and system CPU seconds, peak memory), when it ran it.
  if (fs::exists(dir / "process.json")) flattenJson("process", readJsonFile(dir / "process.json"), r.metrics);
  if (fs::exists(dir / "job.json")) {
    const auto job = readJsonFile(dir / "job.json");
    r.method = job.value("method", r.app);
    r.dataset = job.value("dataset", std::string());
    if (job.contains("params") && job["params"].is_object()) r.params = job["params"];
    if (job.contains("seed") && !job["seed"].is_null()) r.seed = job["seed"].dump();
    if (job.contains("sample_params"))
      for (const auto& k : job["sample_params"]) r.sampleParams.push_back(k.get<std::string>());
  } else {
    // A run made by hand: the method is the app (and its config's "method"/"mode"), the dataset its first input.
    r.method = r.app;
    const auto& cfg = rj.contains("config") ? rj["config"] : nlohmann::json::object();
    for (const char* k : {"method", "mode"})
      if (cfg.contains(k) && cfg[k].is_string()) r.method += " " + cfg[k].get<std::string>();
    if (rj.contains("inputs") && rj["inputs"].is_array() && !rj["inputs"].empty())
      r.dataset = fs::path(rj["inputs"][0].value("path", std::string())).stem().string();
  }
  r.variant = r.method;
  for (const auto& [k, v] : r.params.items())
    if (std::find(r.sampleParams.begin(), r.sampleParams.end(), k) == r.sampleParams.end()) r.variant += " " + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  return r;
}

}  // namespace

std::vector<RunRecord> collectRuns(const std::vector<fs::path>& roots) {
  std::vector<RunRecord> runs;
  for (const auto& root : roots) {
    if (!fs::exists(root)) throwBadInput(root.string(), "no such run directory");
    if (fs::exists(root / "run.json")) {
      runs.push_back(loadRun(root));
      continue;
    }
    std::vector<fs::path> found;
    for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it)
      if (it->is_regular_file() && it->path().filename() == "run.json") {
        // A report's own run log is not a run to report on.
        std::ifstream in(it->path());
        const auto j = nlohmann::json::parse(in, nullptr, false);
        if (j.is_object() && j.value("tool", "") == "amr-eval" && j.contains("config") && j["config"].is_object() &&
            j["config"].value("mode", "") == "report")
          continue;
        found.push_back(it->path().parent_path());
      }
    std::sort(found.begin(), found.end());
    for (const auto& d : found) runs.push_back(loadRun(d));
  }
  if (runs.empty()) throw BadInput("no run.json found under the given directories");
  std::stable_sort(runs.begin(), runs.end(), [](const RunRecord& a, const RunRecord& b) {
    return std::tie(a.app, a.variant, a.dataset) < std::tie(b.app, b.variant, b.dataset);
  });
  return runs;
}

Summary summarize(std::vector<double> v) {
  Summary s;
  s.n = v.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (v.empty()) return {0, nan, nan, nan, nan, nan};
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / double(s.n);
  std::sort(v.begin(), v.end());
  s.median = s.n % 2 ? v[s.n / 2] : 0.5 * (v[s.n / 2 - 1] + v[s.n / 2]);
  if (s.n < 2) {
    s.std = s.ciLo = s.ciHi = nan;
    return s;
  }
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(ss / double(s.n - 1));
  const double t = boost::math::quantile(boost::math::students_t(double(s.n - 1)), 0.975);
  const double h = t * s.std / std::sqrt(double(s.n));
  s.ciLo = s.mean - h;
  s.ciHi = s.mean + h;
  return s;
}

std::string machineDescription() {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  std::string cpu = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return std::string(host) + ", " + cpu + ", " + std::to_string(::sysconf(_SC_NPROCESSORS_ONLN)) + " cores";
}

namespace {

bool isNumber(const nlohmann::json& v) { return v.is_number(); }

std::string cellText(const nlohmann::json& v) {
  if (v.is_number()) return formatNumber(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "";
  return v.dump();
}

std::string fmt(double v) {
  if (std::isnan(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, std::abs(v) >= 1e5 || (std::abs(v) < 1e-3 && v != 0) ? "%.3g" : "%.4g", v);
  return b;
}

std::string htmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

/// Key: variant (method and parameter values) and dataset (the grouping of summary.csv and of the plots).
using Group = std::pair<std::string, std::string>;

std::vector<Group> groupsOf(const std::vector<const RunRecord*>& runs) {
  std::vector<Group> g;
  for (const auto* r : runs)
    if (std::find(g.begin(), g.end(), Group{r->variant, r->dataset}) == g.end()) g.push_back({r->variant, r->dataset});
  return g;
}

std::string groupLabel(const Group& g, bool withDataset) {
  return withDataset && !g.second.empty() ? g.first + " / " + g.second : g.first;
}

bool runSucceeded(const RunRecord& r) {
  if (!r.complete) return false;
  const auto* f = r.metric("found");
  return !f || !f->is_number() || f->get<double>() != 0;
}

/// Values of one metric per variant and dataset, as a box plot over the runs of each variant (and dataset, when
/// several) — or, when every variant has a single run per dataset, as bars grouped by dataset (log scale when
/// the values span more than 100×).
std::optional<Figure> boxOf(const std::vector<RunRecord>& runs, const std::string& metric, const std::string& title) {
  std::vector<const RunRecord*> with;
  for (const auto& r : runs)
    if (const auto* m = r.metric(metric); r.complete && m && m->is_number()) with.push_back(&r);
  if (with.empty()) return std::nullopt;
  const auto groups = groupsOf(with);
  std::vector<std::string> datasets, variants;
  for (const auto& g : groups) {
    if (std::find(datasets.begin(), datasets.end(), g.second) == datasets.end()) datasets.push_back(g.second);
    if (std::find(variants.begin(), variants.end(), g.first) == variants.end()) variants.push_back(g.first);
  }
  Figure f;
  f.file = "box_" + metric + ".png";
  f.title = title;
  f.ylabel = metric;
  std::vector<Figure::Series> perGroup;
  size_t most = 0;
  double lo = 1e300, hi = 0;
  for (const auto& g : groups) {
    Figure::Series s;
    s.label = groupLabel(g, datasets.size() > 1);
    for (const auto* r : with)
      if (Group{r->variant, r->dataset} == g) {
        const double v = r->metric(metric)->get<double>();
        s.y.push_back(v);
        if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
      }
    most = std::max(most, s.y.size());
    perGroup.push_back(std::move(s));
  }
  if (most > 1 || datasets.size() == 1) {
    f.kind = Figure::Kind::Box;
    f.series = std::move(perGroup);
    return f;
  }
  f.kind = Figure::Kind::GroupedBar;
  f.file = "bars_" + metric + ".png";
  f.categories = datasets;
  f.logScale = hi > 100 * lo;
  for (const auto& v : variants) {
    Figure::Series s;
    s.label = v;
    for (const auto& d : datasets) {
      double y = std::numeric_limits<double>::quiet_NaN();
      for (const auto* r : with)
        if (r->variant == v && r->dataset == d) y = r->metric(metric)->get<double>();
      s.y.push_back(y);
    }
    f.series.push_back(std::move(s));
  }
  return f;
}

std::vector<Figure> figuresFor(const std::vector<RunRecord>& runs) {
  std::vector<Figure> figs;
  std::vector<std::string> names;
  for (const auto& r : runs)
    for (const auto& [k, v] : r.metrics)
      if (isNumber(v) && std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
  // ATE per method.
  for (const auto& n : names)
    if (n.rfind("ate_rmse", 0) == 0)
      if (auto f = boxOf(runs, n, "ATE RMSE per method (" + n + ")")) figs.push_back(*f);
  // Error over time from steps.csv (columns t and gt_err), one line per method and dataset (its first run).
  {
    Figure f;
    f.kind = Figure::Kind::Line;
    f.file = "error_over_time.png";
    f.title = "Position error over time (first run of each method)";
    f.xlabel = "t - t0 (s)";
    f.ylabel = "gt_err (m)";
    std::set<Group> seen;
    for (const auto& r : runs) {
      if (!r.complete || seen.count({r.variant, r.dataset}) || !fs::exists(r.dir / "steps.csv")) continue;
      try {
        const auto t = CsvTable::read(r.dir / "steps.csv");
        if (!t.column("t") || !t.column("gt_err")) continue;
        Figure::Series s;
        s.label = groupLabel({r.variant, r.dataset}, true);
        const auto ts = t.numbers("t");
        const size_t ce = t.requireColumn("gt_err");
        for (size_t i = 0; i < t.rows(); ++i) {
          if (t.cell(i, ce) == "nan" || t.cell(i, ce).empty()) continue;
          s.x.push_back(ts[i] - ts[0]);
          s.y.push_back(t.number(i, ce));
        }
        if (s.x.empty()) continue;
        seen.insert({r.variant, r.dataset});
        f.series.push_back(std::move(s));
      } catch (const BadInput&) {
        continue;  // a steps.csv without usable numbers: no line for it
      }
      if (f.series.size() >= 10) break;
    }
    if (!f.series.empty()) figs.push_back(std::move(f));
  }
  // Planners: success rate and time per method.
  {
    std::vector<const RunRecord*> planners;
    for (const auto& r : runs)
      if (r.metric("found") || r.exitStatus == 3 || r.app.find("plan") != std::string::npos) planners.push_back(&r);
    if (!planners.empty()) {
      Figure f;
      f.file = "planner_success.png";
      f.title = "Planner success rate";
      f.ylabel = "share of runs with a path";
      const auto groups = groupsOf(planners);
      std::vector<std::string> datasets, variants;
      for (const auto& g : groups) {
        if (std::find(datasets.begin(), datasets.end(), g.second) == datasets.end()) datasets.push_back(g.second);
        if (std::find(variants.begin(), variants.end(), g.first) == variants.end()) variants.push_back(g.first);
      }
      auto rate = [&](const Group& g) {
        size_t n = 0, ok = 0;
        for (const auto* r : planners)
          if (Group{r->variant, r->dataset} == g) ++n, ok += runSucceeded(*r);
        return n ? double(ok) / double(n) : std::numeric_limits<double>::quiet_NaN();
      };
      if (datasets.size() > 1) {  // bars grouped by dataset, one colour per variant
        f.kind = Figure::Kind::GroupedBar;
        f.categories = datasets;
        for (const auto& v : variants) {
          Figure::Series s;
          s.label = v;
          for (const auto& d : datasets) s.y.push_back(rate({v, d}));
          f.series.push_back(std::move(s));
        }
      } else {
        f.kind = Figure::Kind::Bar;
        for (const auto& g : groups) {
          Figure::Series bar;
          bar.label = g.first;
          bar.y = {rate(g)};
          f.series.push_back(std::move(bar));
        }
      }
      figs.push_back(std::move(f));
      std::vector<RunRecord> pr;
      for (const auto* r : planners) pr.push_back(*r);
      if (auto t = boxOf(pr, "time_ms", "Planning time per method")) figs.push_back(*t);
    }
  }
  // Per-step time (filters), build time (skeletons, roadmaps) and ZMP margins (gaits), when present.
  if (auto f = boxOf(runs, "step_ms_mean", "Mean time per step")) figs.push_back(*f);
  if (auto f = boxOf(runs, "build_ms", "Build time per method")) figs.push_back(*f);
  for (const auto& n : names)
    if (n.find("zmp") != std::string::npos)
      if (auto f = boxOf(runs, n, "ZMP margin per method (" + n + ")")) figs.push_back(*f);
  if (figs.empty() && !names.empty())
    if (auto f = boxOf(runs, names[0], names[0] + " per method")) figs.push_back(*f);
  for (auto& f : figs)  // file-name safe
    for (auto& c : f.file)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  return figs;
}

/// Headline metrics of one app for the tables: the ones a reader compares first, at most 6.
std::vector<std::string> headlineMetrics(const std::vector<const RunRecord*>& runs) {
  static const std::regex key("(^|_)(ate|rmse|err|error|ms|time|length|found|success|zmp|nees|margin|solved|speed)(_|$)");
  std::vector<std::string> all, keyed;
  for (const auto* r : runs)
    for (const auto& [k, v] : r->metrics)
      if (isNumber(v) && std::find(all.begin(), all.end(), k) == all.end()) {
        all.push_back(k);
        if (std::regex_search(k, key) && k.find('.') == std::string::npos) keyed.push_back(k);
      }
  auto& pick = keyed.empty() ? all : keyed;
  if (pick.size() > 6) pick.resize(6);
  return pick;
}

struct Table {
  std::string caption;
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;
};

std::string markdown(const Table& t) {
  std::string s = t.caption.empty() ? "" : t.caption + "\n\n";
  s += "|";
  for (const auto& h : t.head) s += " " + h + " |";
  s += "\n|";
  for (size_t i = 0; i < t.head.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& r : t.rows) {
    s += "|";
    for (const auto& c : r) s += " " + c + " |";
    s += "\n";
  }
  return s + "\n";
}

std::string html(const Table& t) {
  std::string s = t.caption.empty() ? "" : "<p>" + htmlEscape(t.caption) + "</p>\n";
  s += "<table>\n<tr>";
  for (const auto& h : t.head) s += "<th>" + htmlEscape(h) + "</th>";
  s += "</tr>\n";
  for (const auto& r : t.rows) {
    s += "<tr>";
    for (const auto& c : r) s += "<td>" + htmlEscape(c) + "</td>";
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

}  // namespace

void writeReport(const std::vector<RunRecord>& runs, const fs::path& outDir, const ReportOptions& opt) {
  ensureDirectory(outDir);
  // results.csv: one row per run.
  std::vector<std::string> paramCols, metricCols;
  for (const auto& r : runs) {
    for (const auto& [k, v] : r.params.items())
      if (std::find(paramCols.begin(), paramCols.end(), k) == paramCols.end()) paramCols.push_back(k);
    for (const auto& [k, v] : r.metrics)
      if (std::find(metricCols.begin(), metricCols.end(), k) == metricCols.end()) metricCols.push_back(k);
  }
  std::vector<std::string> head = {"dir", "app", "method", "dataset", "seed", "complete", "exit_status"};
  for (const auto& p : paramCols) head.push_back("param_" + p);
  for (const auto& m : metricCols) head.push_back(m);
  for (auto& h : head) h = csvField(h);
  CsvWriter results(outDir / "results.csv", head);
  for (const auto& r : runs) {
    std::vector<std::string> row = {csvField(r.dir.string()), csvField(r.app), csvField(r.method), csvField(r.dataset),
                                    r.seed, r.complete ? "1" : "0", std::to_string(r.exitStatus)};
    for (const auto& p : paramCols) row.push_back(r.params.contains(p) ? csvField(cellText(r.params[p])) : "");
    for (const auto& m : metricCols) {
      const auto* v = r.metric(m);
      row.push_back(v ? csvField(cellText(*v)) : "");
    }
    results.rowText(row);
  }
  results.commit();

  // summary.csv: per method, dataset and numeric metric over the complete runs; "success" = share complete.
  CsvWriter summary(outDir / "summary.csv",
                    {"app", "variant", "dataset", "metric", "n", "mean", "median", "std", "ci95_lo", "ci95_hi"});
  std::vector<std::tuple<std::string, std::string, std::string>> groups;  // app, method, dataset
  for (const auto& r : runs)
    if (std::find(groups.begin(), groups.end(), std::make_tuple(r.app, r.variant, r.dataset)) == groups.end())
      groups.emplace_back(r.app, r.variant, r.dataset);
  auto summaryRow = [&](const std::tuple<std::string, std::string, std::string>& g, const std::string& metric,
                        const Summary& s) {
    summary.rowText({csvField(std::get<0>(g)), csvField(std::get<1>(g)), csvField(std::get<2>(g)), csvField(metric),
                     std::to_string(s.n), formatNumber(s.mean), formatNumber(s.median), formatNumber(s.std),
                     formatNumber(s.ciLo), formatNumber(s.ciHi)});
  };
  for (const auto& g : groups) {
    std::vector<double> success;
    for (const auto& r : runs)
      if (std::make_tuple(r.app, r.variant, r.dataset) == g) success.push_back(runSucceeded(r) ? 1 : 0);
    summaryRow(g, "success", summarize(success));
    for (const auto& m : metricCols) {
      std::vector<double> v;
      for (const auto& r : runs)
        if (std::make_tuple(r.app, r.variant, r.dataset) == g && r.complete)
          if (const auto* x = r.metric(m); x && x->is_number()) v.push_back(x->get<double>());
      if (!v.empty()) summaryRow(g, m, summarize(v));
    }
  }
  summary.commit();

  // Tables per app: method, dataset, runs, succeeded, then mean ± std of its headline metrics.
  std::vector<Table> tables;
  std::vector<std::string> apps;
  for (const auto& r : runs)
    if (std::find(apps.begin(), apps.end(), r.app) == apps.end()) apps.push_back(r.app);
  for (const auto& app : apps) {
    std::vector<const RunRecord*> mine;
    for (const auto& r : runs)
      if (r.app == app) mine.push_back(&r);
    Table t;
    t.caption = app;
    t.head = {"method and parameters", "dataset", "runs", "succeeded"};
    const auto keys = headlineMetrics(mine);
    for (const auto& k : keys) t.head.push_back(k);
    for (const auto& g : groupsOf(mine)) {
      std::vector<std::string> row = {g.first, g.second};
      size_t n = 0, ok = 0;
      for (const auto* r : mine)
        if (Group{r->variant, r->dataset} == g) ++n, ok += runSucceeded(*r);
      row.push_back(std::to_string(n));
      row.push_back(std::to_string(ok));
      for (const auto& k : keys) {
        std::vector<double> v;
        for (const auto* r : mine)
          if (Group{r->variant, r->dataset} == g && r->complete)
            if (const auto* x = r->metric(k); x && x->is_number()) v.push_back(x->get<double>());
        const auto s = summarize(v);
        row.push_back(s.n == 0 ? "–" : s.n == 1 ? fmt(s.mean) : fmt(s.mean) + " ± " + fmt(s.std));
      }
      t.rows.push_back(row);
    }
    tables.push_back(std::move(t));
  }
  Table failed;
  failed.caption = "Runs that did not complete";
  failed.head = {"run", "app", "exit status", "error"};
  for (const auto& r : runs)
    if (!r.complete) failed.rows.push_back({r.dir.filename().string(), r.app, std::to_string(r.exitStatus), r.error});

  std::vector<Figure> figs;
  std::vector<fs::path> pngs;
  if (opt.plots) {
    figs = figuresFor(runs);
    pngs = renderFigures(figs, outDir / "plots", {true, true});  // figures.json kept, stale PNGs removed
  }

  size_t complete = 0;
  for (const auto& r : runs) complete += r.complete;
  const std::string when = isoTimeNow();
  const std::string intro = "Generated " + when + " on " + machineDescription() + " from " + std::to_string(runs.size()) +
                            " runs (" + std::to_string(complete) + " complete, " + std::to_string(runs.size() - complete) +
                            " not). Tables: mean ± standard deviation over the complete runs; median and the 95 % "
                            "interval of the mean are in summary.csv, every run in results.csv.";
  std::string md = "# " + opt.title + "\n\n" + intro + "\n\n";
  std::string ht = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + htmlEscape(opt.title) +
                   "</title>\n<style>body{font-family:sans-serif;margin:24px;color:#222;background:#fff}"
                   "table{border-collapse:collapse;margin:8px 0 20px}td,th{border:1px solid #999;padding:3px 8px;"
                   "text-align:right}th{background:#eee}img.plot{display:block;margin:10px 0;max-width:100%}"
                   "</style></head><body>\n<h1>" + htmlEscape(opt.title) + "</h1>\n<p>" + htmlEscape(intro) + "</p>\n";
  md += "## Results\n\n";
  ht += "<h2>Results</h2>\n";
  for (const auto& t : tables) {
    md += markdown(t);
    ht += html(t);
  }
  if (!figs.empty()) {
    md += "## Plots\n\n";
    ht += "<h2>Plots</h2>\n";
    for (size_t i = 0; i < figs.size(); ++i) {
      md += "![" + figs[i].title + "](plots/" + figs[i].file + ")\n\n";
      ht += "<h3>" + htmlEscape(figs[i].title) + "</h3>\n<img class=\"plot\" alt=\"" + htmlEscape(figs[i].title) +
            "\" src=\"data:image/png;base64," + base64File(pngs[i]) + "\">\n";
    }
  }
  if (!failed.rows.empty()) {
    md += "## Failures\n\n" + markdown(failed);
    ht += "<h2>Failures</h2>\n" + html(failed);
  }
  ht += "</body></html>\n";
  writeFileAtomically(outDir / "report.md", md);
  writeFileAtomically(outDir / "report.html", ht);
}

}  // namespace amr::eval
