#include "amr/io/rawlog_writer.hpp"

#include <algorithm>
#include <cmath>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/serialization/CArchive.h>

#include "amr/core/atomic_file.hpp"
#include "amr/core/error.hpp"

namespace amr::io {

std::filesystem::path rawlogSibling(const std::filesystem::path& rawlog, const std::string& suffix) {
  std::filesystem::path p = rawlog;
  if (p.extension() == ".gz") p.replace_extension();
  if (p.extension() == ".rawlog") p.replace_extension();
  return std::filesystem::path(p.string() + suffix);
}

RawlogFormat parseRawlogFormat(const std::string& s) {
  if (s == "sf") return RawlogFormat::SensoryFrames;
  if (s == "obs") return RawlogFormat::Observations;
  throw BadInput("--format: '" + s + "' is not one of sf, obs");
}

namespace {
mrpt::Clock::time_point stamp(double t) { return mrpt::Clock::fromDouble(t); }
mrpt::poses::CPose3D pose3(const Pose2& p) { return mrpt::poses::CPose3D(p.x, p.y, 0, p.yaw, 0, 0); }

mrpt::obs::CObservation2DRangeScan::Ptr makeScan(const RangeScan& s, double tStep) {
  auto o = mrpt::obs::CObservation2DRangeScan::Create();
  o->sensorLabel = "LASER";
  o->timestamp = stamp(s.t != 0 ? s.t : tStep);
  const size_t n = s.ranges.size();
  o->aperture = float(std::abs(s.angleIncrement) * double(n > 1 ? n - 1 : 1));
  o->rightToLeft = s.angleIncrement >= 0;
  Pose2 sp = s.sensorPose;
  // MRPT's beams are symmetric about the sensor x axis; rotate the sensor onto the scan's centre.
  const double centre = s.angleStart + 0.5 * s.angleIncrement * double(n > 1 ? n - 1 : 0);
  sp.yaw = wrapAngle(sp.yaw + centre);
  o->sensorPose = pose3(sp);
  o->maxRange = s.maxRange;
  o->stdError = float(s.rangeStd);
  o->resizeScan(n);
  for (size_t i = 0; i < n; ++i) {
    o->setScanRange(i, s.ranges[i]);
    o->setScanRangeValidity(i, i < s.valid.size() ? s.valid[i] != 0 : true);
  }
  return o;
}

mrpt::obs::CObservationBearingRange::Ptr makeBearing(const RangeBearingScan& s, double tStep) {
  auto o = mrpt::obs::CObservationBearingRange::Create();
  o->sensorLabel = "BEARING_RANGE";
  o->timestamp = stamp(s.t != 0 ? s.t : tStep);
  o->setSensorPose(pose3(s.sensorPose));
  o->minSensorDistance = 0;
  o->maxSensorDistance = float(s.maxRange);
  o->fieldOfView_yaw = float(s.fieldOfView);
  o->fieldOfView_pitch = 0;
  // One measurement with its own covariance: every measurement carries one (MRPT stores either form, not both).
  o->validCovariances = std::any_of(s.items.begin(), s.items.end(), [](const auto& it) { return bool(it.covariance); });
  o->sensor_std_range = float(s.rangeStd);
  o->sensor_std_yaw = float(s.bearingStd);
  o->sensor_std_pitch = 0;
  for (const auto& it : s.items) {
    mrpt::obs::CObservationBearingRange::TMeasurement m;
    m.range = float(it.range);
    m.yaw = float(it.bearing);
    m.pitch = 0;
    m.landmarkID = it.id;
    m.covariance.setZero();
    if (o->validCovariances) {
      const Eigen::Matrix2d c =
          it.covariance ? *it.covariance : Eigen::Vector2d(s.rangeStd * s.rangeStd, s.bearingStd * s.bearingStd).asDiagonal().toDenseMatrix();
      for (int r = 0; r < 2; ++r)
        for (int k = 0; k < 2; ++k) m.covariance(r, k) = c(r, k);
    }
    o->sensedData.push_back(m);
  }
  return o;
}
}  // namespace

struct RawlogWriter::Impl {
  std::string file;
  RawlogFormat format;
  std::unique_ptr<AtomicPath> tmp;
  ::mrpt::io::CFileGZOutputStream out;
  std::unique_ptr<mrpt::serialization::CArchive> arch;
  size_t steps = 0;
  Pose2 odo;
};

RawlogWriter::RawlogWriter(const std::filesystem::path& file, RawlogFormat format, int compression)
    : impl_(std::make_unique<Impl>()) {
  auto& d = *impl_;
  d.file = file.string();
  d.format = format;
  if (file.has_parent_path()) ensureDirectory(file.parent_path());
  d.tmp = std::make_unique<AtomicPath>(file);
  if (!d.out.open(d.tmp->temp().string(), compression)) throwBadInput(d.file, "cannot write rawlog");
  d.arch = mrpt::serialization::archiveUniquePtrFrom(d.out);
}

RawlogWriter::~RawlogWriter() = default;

void RawlogWriter::write(const RawlogStep& step) {
  using namespace mrpt::obs;
  auto& d = *impl_;
  auto& ar = *d.arch;
  if (d.format == RawlogFormat::SensoryFrames) {
    CActionCollection acts;
    CActionRobotMovement2D mv;
    mv.timestamp = stamp(step.t);
    mv.estimationMethod = CActionRobotMovement2D::emOdometry;
    const Pose2 delta = step.odometry ? step.odometry->delta : Pose2{};
    const mrpt::poses::CPose2D mean(delta.x, delta.y, delta.yaw);
    mrpt::math::CMatrixDouble33 cov;
    cov.setZero();
    if (step.odometry && step.odometry->covariance) cov = mrpt::math::CMatrixDouble33(*step.odometry->covariance);
    mv.rawOdometryIncrementReading = mean;
    if (!step.odometry || !step.odometry->covariance) {
      // No covariance known (e.g. CARMEN logs): MRPT's default Gaussian motion model.
      mv.computeFromOdometry(mean, CActionRobotMovement2D::TMotionModelOptions());
    } else {
    // MRPT re-derives poseChange from its motion model when it loads an emOdometry action, so a
    // covariance diag(s^2, s^2, p^2) is stored as the Gaussian model with a1..a4 = 0,
    // minStdXY = s, minStdPHI = p; any other covariance as an explicit Gaussian poseChange.
    const bool isotropic = cov(0, 1) == 0 && cov(0, 2) == 0 && cov(1, 2) == 0 && cov(0, 0) == cov(1, 1);
    if (isotropic) {
      CActionRobotMovement2D::TMotionModelOptions mm;
      mm.modelSelection = CActionRobotMovement2D::mmGaussian;
      mm.gaussianModel = {0, 0, 0, 0, std::sqrt(cov(0, 0)), std::sqrt(cov(2, 2))};
      mv.computeFromOdometry(mean, mm);
    } else {
      mv.estimationMethod = CActionRobotMovement2D::emScan2DMatching;
      mv.poseChange = mrpt::poses::CPosePDF::Ptr(new mrpt::poses::CPosePDFGaussian(mean, cov));
    }
    }
    acts.insert(mv);
    CSensoryFrame sf;
    for (const auto& s : step.scans) sf.insert(makeScan(s, step.t));
    for (const auto& b : step.landmarks) sf.insert(makeBearing(b, step.t));
    ar << acts << sf;
  } else {
    if (step.odometry) d.odo = d.odo.compose(step.odometry->delta);
    auto o = CObservationOdometry::Create();
    o->sensorLabel = "ODOMETRY";
    o->timestamp = stamp(step.t);
    o->odometry = mrpt::poses::CPose2D(d.odo.x, d.odo.y, d.odo.yaw);
    ar << *o;
    for (const auto& s : step.scans) ar << *makeScan(s, step.t);
    for (const auto& b : step.landmarks) ar << *makeBearing(b, step.t);
  }
  ++d.steps;
}

size_t RawlogWriter::stepsWritten() const { return impl_->steps; }

void RawlogWriter::commit() {
  auto& d = *impl_;
  d.arch.reset();
  d.out.close();
  d.tmp->commit();
}

}  // namespace amr::io
