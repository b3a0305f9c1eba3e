#pragma once
// Streaming reader of MRPT rawlogs, both layouts (action / sensory-frame pairs, and
// observation-only with CObservationOdometry), plain or gzipped. Yields one RawlogStep per
// action/SF pair (or per observation group between odometry readings in the obs layout).
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "amr/core/pose2.hpp"

namespace amr::io {

/// Odometry increment since the previous step, in the robot frame at the previous step.
struct OdometryIncrement {
  Pose2 delta;
  std::optional<Eigen::Matrix3d> covariance;  ///< where the rawlog carries one
  /// A 3-D action's out-of-plane part (z in m, pitch and roll in rad); zero for planar ones.
  Eigen::Vector3d outOfPlane = Eigen::Vector3d::Zero();
};

/// A planar range scan (CObservation2DRangeScan). Beam k has angle angleStart + k * angleIncrement
/// in the sensor frame; sensorPose is the sensor on the robot.
struct RangeScan {
  double t = 0;
  Pose2 sensorPose;
  double angleStart = 0, angleIncrement = 0;
  float maxRange = 0;
  std::vector<float> ranges;
  std::vector<uint8_t> valid;  ///< MRPT's per-beam validity
  double rangeStd = 0.01;
};

struct RangeBearing {
  RangeBearing(int id_ = -1, double range_ = 0, double bearing_ = 0, std::optional<Eigen::Matrix2d> cov = std::nullopt)
      : id(id_), range(range_), bearing(bearing_), covariance(std::move(cov)) {}
  int id;  ///< landmark id, -1 when unknown
  double range, bearing;
  double elevation = 0;  ///< the reading's pitch (rad; a 3-D sensor's landmarks off its plane), 0 for planar ones
  /// This measurement's own (range, bearing) covariance, where the sensor's noise depends on the measurement
  /// (MRPT's validCovariances); absent: the observation's rangeStd / bearingStd apply.
  std::optional<Eigen::Matrix2d> covariance;
};

/// Range-bearing observations (CObservationBearingRange).
struct RangeBearingScan {
  double t = 0;
  Pose2 sensorPose;
  std::vector<RangeBearing> items;
  double rangeStd = 0, bearingStd = 0;  ///< as stored in the observation (0 if absent, or per measurement)
  double maxRange = 0, fieldOfView = 0;
};

struct RawlogStep {
  double t = 0;  ///< seconds (UNIX time as MRPT stores it)
  std::optional<OdometryIncrement> odometry;
  std::vector<RangeScan> scans;
  std::vector<RangeBearingScan> landmarks;
};

struct RawlogReaderOptions {
  bool allowTruncated = false;  ///< stop at damage with a warning instead of throwing BadInput
};

class RawlogReader {
 public:
  /// Throws BadInput naming the file when it cannot be opened or is not a rawlog.
  explicit RawlogReader(const std::filesystem::path& file, RawlogReaderOptions opt = {});
  ~RawlogReader();
  RawlogReader(RawlogReader&&) noexcept;
  /// Reads the next step; false at the end. A damaged file throws BadInput (file, object index)
  /// unless allowTruncated, where it warns once on stderr and returns false.
  bool next(RawlogStep& step);
  size_t stepsRead() const;
  bool truncated() const;  ///< ended at damage (allowTruncated)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads all steps at once.
std::vector<RawlogStep> readRawlog(const std::filesystem::path& file, RawlogReaderOptions opt = {});

}  // namespace amr::io
