// Time of one correlative search (libs/localization/src/correlative_search.cpp): the coarse lattice by branch
// and bound (the default) against the exhaustive lattice, on a rawlog's real scans at their reference poses.
// Usage: bench_localization_correlative RAWLOG MAP GT.tum [window=1.5] [angularWindow=1.6] [searches=200]
//        [repeats=3]
// Each search starts from the reference pose moved by up to half the window (and half the angular window),
// seeded, so that both modes search the same problems; timing is the best of `repeats` alternating passes.
// Prints ms per search for each mode, their ratio, how many searches ended on the same pose and how many ended
// within 0.1 m / 2 deg of the reference pose.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "amr/core/tum.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/localization/correlative_search.hpp"
#include "amr/localization/localization_run.hpp"
#include "amr/localization/rawlog_scan.hpp"
#include "amr/maps/map_io.hpp"

using namespace amr;
using namespace amr::localization;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: bench_localization_correlative RAWLOG MAP GT.tum [window=1.5] [angularWindow=1.6] "
                 "[searches=200] [repeats=3]\n";
    return 2;
  }
  try {
    const double window = argc > 4 ? std::stod(argv[4]) : 1.5, angular = argc > 5 ? std::stod(argv[5]) : 1.6;
    const int searches = argc > 6 ? std::stoi(argv[6]) : 200, repeats = argc > 7 ? std::stoi(argv[7]) : 3;
    const maps::OccupancyGrid map = maps::loadMap(argv[2]);
    const LikelihoodField field(map, 1.0, 2.0);  // amr-localize's defaults
    const CorrelativeMatcher matcher(field, map);
    const std::vector<io::RawlogStep> steps = io::readRawlog(argv[1]);
    std::vector<StampedPose2> gt = readTum(argv[3]);
    std::sort(gt.begin(), gt.end(), [](const StampedPose2& a, const StampedPose2& b) { return a.t < b.t; });
    const auto truth = groundTruthAtSteps(steps, gt, false, std::string(argv[3]) + " against " + argv[1]);
    struct Problem {
      Scan scan;
      Pose2 truth, centre;
    };
    std::vector<Problem> problems;
    std::vector<size_t> withScan;
    for (size_t k = 0; k < steps.size(); ++k)
      if (!steps[k].scans.empty() && truth[k]) withScan.push_back(k);
    if (withScan.empty()) throw std::runtime_error("no scans with a reference pose");
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ut(-0.5 * window, 0.5 * window), ur(-0.5 * angular, 0.5 * angular);
    for (int i = 0; i < searches; ++i) {
      const size_t k = withScan[size_t(i) * withScan.size() / size_t(searches)];
      const Pose2 t = *truth[k];
      problems.push_back({scanFromRawlog(steps[k].scans.front()), t,
                          {t.x + ut(rng), t.y + ut(rng), wrapAngle(t.yaw + ur(rng))}});
    }
    CorrelativeSearchOptions bnb{window, angular, 90, 2}, exhaustive = bnb;
    exhaustive.branchAndBound = false;
    matcher.prepare(bnb);
    std::vector<CorrelativeMatch> a(problems.size()), b(problems.size());
    const auto pass = [&](const CorrelativeSearchOptions& o, std::vector<CorrelativeMatch>& out) {
      const auto t0 = std::chrono::steady_clock::now();
      for (size_t i = 0; i < problems.size(); ++i) out[i] = matcher.search(problems[i].scan, problems[i].centre, o);
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
             double(problems.size());
    };
    double ta = 1e30, tb = 1e30;
    for (int r = 0; r < repeats; ++r) ta = std::min(ta, pass(bnb, a)), tb = std::min(tb, pass(exhaustive, b));
    int same = 0, nearA = 0, nearB = 0;
    const auto near = [](const Pose2& p, const Pose2& q) {
      return std::hypot(p.x - q.x, p.y - q.y) < 0.1 && std::abs(wrapAngle(p.yaw - q.yaw)) < deg2rad(2.0);
    };
    for (size_t i = 0; i < problems.size(); ++i) {
      same += a[i].pose.x == b[i].pose.x && a[i].pose.y == b[i].pose.y && a[i].pose.yaw == b[i].pose.yaw;
      nearA += near(a[i].pose, problems[i].truth), nearB += near(b[i].pose, problems[i].truth);
    }
    std::printf(
        "window %.2f m / %.2f rad, %zu searches: branch and bound %.3f ms, exhaustive %.3f ms (%.1fx); same pose "
        "%d; at the reference pose %d / %d\n",
        window, angular, problems.size(), ta, tb, tb / ta, same, nearA, nearB);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_localization_correlative: " << e.what() << "\n";
    return 2;
  }
}
