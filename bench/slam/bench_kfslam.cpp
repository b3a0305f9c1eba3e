// Peer of amr-slam for the speed comparison: MRPT's CRangeBearingKFSLAM2D (the filter of the kf-slam app) run
// over a rawlog with a kf-slam INI file, timing only the filter call of each step
// (processActionObservation, as amr-slam's step_ms times only its predict + update), with the same clock.
// Reading the rawlog, the per-step state copies and the logs of the kf-slam app are outside the timing.
// Writes OUT/steps.csv (t = step index, step_ms, landmarks), OUT/trajectory.tum (stamped by step index),
// OUT/landmarks.csv (id, x, y) and prints, against ground truth when given, the
// landmark mean error as kf-slam prints it (landmarks matched by id), the landmark RMSE and the ATE (SE(2)-aligned
// and unaligned, step k matched to row k + 1 of MRPT's *_ground_truth_robot_path.txt when it has one row more
// than the steps, as amr-slam matches it).
// usage: bench_slam_kfslam RAWLOG KF.ini OUT_DIR [GT_LANDMARKS.txt GT_PATH.txt]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/math/CMatrixDynamic.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/slam/CRangeBearingKFSLAM2D.h>
#include <vector>

#include "amr/core/csv.hpp"
#include "amr/core/landmark.hpp"
#include "amr/core/tum.hpp"
#include "amr/eval/landmark_metrics.hpp"
#include "amr/eval/trajectory_metrics.hpp"

using namespace amr;

int main(int argc, char** argv) {
  if (argc != 4 && argc != 6) {
    std::fprintf(stderr, "usage: bench_slam_kfslam RAWLOG KF.ini OUT_DIR [GT_LANDMARKS.txt GT_PATH.txt]\n");
    return 2;
  }
  const std::filesystem::path out = argv[3];
  std::filesystem::create_directories(out);
  mrpt::slam::CRangeBearingKFSLAM2D kf;
  kf.loadOptions(mrpt::config::CConfigFile(argv[2]));
  mrpt::io::CFileGZInputStream file(argv[1]);
  auto in = mrpt::serialization::archiveFrom(file);
  mrpt::obs::CActionCollection::Ptr action;
  mrpt::obs::CSensoryFrame::Ptr sf;
  size_t entry = 0;
  CsvWriter csv(out / "steps.csv", {"t", "step_ms", "landmarks"});
  std::vector<StampedPose2> path;
  double msSum = 0;
  mrpt::poses::CPosePDFGaussian pose;
  std::vector<mrpt::math::TPoint2D> lms;
  std::map<unsigned int, mrpt::maps::CLandmark::TLandmarkID> ids;
  mrpt::math::CVectorDouble state;
  mrpt::math::CMatrixDouble cov;
  while (mrpt::obs::CRawlog::readActionObservationPair(in, action, sf, entry)) {
    const auto t0 = std::chrono::steady_clock::now();
    kf.processActionObservation(action, sf);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    msSum += ms;
    kf.getCurrentRobotPose(pose);
    path.push_back({double(path.size()), {pose.mean.x(), pose.mean.y(), pose.mean.phi()}});
    csv.row({double(path.size() - 1), ms, double(kf.getNumberOfLandmarksInTheMap())});
  }
  csv.commit();
  writeTum(out / "trajectory.tum", path);
  kf.getCurrentState(pose, lms, ids, state, cov);
  std::vector<Landmark> est;
  for (size_t i = 0; i < lms.size(); ++i) est.push_back({int(ids[unsigned(i)]), lms[i].x, lms[i].y});
  writeLandmarksCsv(out / "landmarks.csv", est);
  std::printf("steps %zu, landmarks %zu, mean step %.6f ms\n", path.size(), lms.size(), msSum / double(path.size()));
  if (argc == 6) {
    mrpt::math::CMatrixDouble gtLm, gtPath;
    gtLm.loadFromTextFile(argv[4]);
    gtPath.loadFromTextFile(argv[5]);
    std::vector<Landmark> truth;
    for (int r = 0; r < int(gtLm.rows()); ++r)
      truth.push_back({gtLm.cols() >= 7 ? int(gtLm(r, 6)) : r, gtLm(r, 0), gtLm(r, 1)});
    eval::LandmarkOptions lo;
    lo.align = eval::Alignment::None;
    const auto lm = eval::evaluateLandmarks(est, truth, lo);
    lo.align = eval::Alignment::SE2;
    const auto la = eval::evaluateLandmarks(est, truth, lo);
    std::printf("landmark mean error %.6f m, RMSE %.6f m (%.6f m aligned), matched %zu\n", lm.mean, lm.rmse, la.rmse,
                lm.matched);
    const size_t offset = size_t(gtPath.rows()) == path.size() + 1 ? 1 : 0;
    std::vector<StampedPose2> gt;
    for (size_t k = 0; k < path.size() && k + offset < size_t(gtPath.rows()); ++k)
      gt.push_back({double(k), {gtPath(int(k + offset), 0), gtPath(int(k + offset), 1), gtPath(int(k + offset), 3)}});
    eval::TrajectoryOptions to;
    to.maxDt = 0.1;
    const auto al = eval::evaluateTrajectory(path, gt, to);
    to.align = eval::Alignment::None;
    const auto un = eval::evaluateTrajectory(path, gt, to);
    std::printf("ATE RMSE %.6f m (SE(2)-aligned), %.6f m unaligned\n", al.ateRmse, un.ateRmse);
  }
  return 0;
}
