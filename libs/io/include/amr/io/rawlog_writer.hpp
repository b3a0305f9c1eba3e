#pragma once
// Writing MRPT rawlogs (gzip-compressed, as MRPT's own tools write them), atomically.
//   SensoryFrames: one CActionCollection (CActionRobotMovement2D with a CPosePDFGaussian
//                  poseChange carrying the odometry covariance) + one CSensoryFrame per step.
//   Observations:  CObservationOdometry (accumulated odometry, no covariance: MRPT's class has
//                  none) followed by the step's observations.
#include <filesystem>
#include <memory>
#include <string>

#include "amr/io/rawlog_reader.hpp"

namespace amr::io {

enum class RawlogFormat { SensoryFrames, Observations };

/// The companion file of a rawlog: OUT.rawlog[.gz] -> OUT<suffix> (e.g. ".gt.tum", ".landmarks.csv").
std::filesystem::path rawlogSibling(const std::filesystem::path& rawlog, const std::string& suffix);

/// "sf" | "obs" -> format; throws BadInput otherwise.
RawlogFormat parseRawlogFormat(const std::string& s);

class RawlogWriter {
 public:
  /// compression 0..9 (0 = plain file). Nothing appears at `file` until commit().
  explicit RawlogWriter(const std::filesystem::path& file, RawlogFormat format = RawlogFormat::SensoryFrames,
                        int compression = 6);
  ~RawlogWriter();
  /// Appends one step. A step without odometry gets a zero increment in the SF layout; an increment
  /// without covariance gets the one of MRPT's default Gaussian motion model.
  /// Scans whose beams are not symmetric about the sensor axis are stored with the sensor
  /// yaw rotated so the geometry is preserved (MRPT's scans are symmetric by definition).
  void write(const RawlogStep& step);
  size_t stepsWritten() const;
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace amr::io
