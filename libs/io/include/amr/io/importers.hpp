#pragma once
// Importers of public datasets into rawlog steps (see docs/io.md and each dataset's SOURCE.md).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "amr/io/rawlog_reader.hpp"
#include "amr/io/simulator.hpp"

namespace amr::io {

struct ImportedLog {
  std::vector<RawlogStep> steps;
  /// CARMEN corrected poses / MRCLAM Vicon at step times; Victoria Park: the GPS fixes at their own times
  /// (positions only: yaw 0, not measured)
  std::vector<StampedPose2> reference;
  std::vector<Landmark> landmarks;      ///< surveyed landmarks (MRCLAM)
  size_t dropped = 0;                   ///< measurements dropped (other robots, unknown barcodes)
  std::vector<std::string> notes;
  std::map<std::string, double> metrics;  ///< importer checks for run.json (e.g. the step timing's residual)
};

struct CarmenOptions {
  /// Readings >= this are "no return" (invalid). <= 0: auto, 0.999 x the largest reading in the log.
  double maxRange = 0;
  /// Beam k at -fov/2 + k * fov/n (n = 180, 360 beams) or fov/(n-1) (181, 361), fov = 180 deg.
  /// centred = true puts n = 180/360 beams symmetric (-89.5 .. 89.5 deg) instead.
  bool centredBeams = false;
  /// When the FLASER timestamps do not increase (constant, zero, low precision, garbled), scan k gets
  /// t = k x nominalPeriod (s), the reference poses too, and a note says so.
  double nominalPeriod = 1.0;
};

/// CARMEN log (ODOM/FLASER/RLASER): one step per FLASER with the odometry increment of the ODOM
/// lines since the previous scan (the ODOM line repeating a FLASER's pose re-bases the odometry, no increment).
ImportedLog importCarmen(const std::filesystem::path& log, const CarmenOptions& opt = {});

struct MrclamOptions {
  int robot = 1;
  double maxStepDt = 0.5;  ///< a step at least this often when no measurement arrives (s)
  bool knownIds = true;    ///< false: observations without ids (-1), for data association
};
/// UTIAS MRCLAM: velocity commands integrated into increments, a step per measurement time,
/// barcodes mapped to landmark subject numbers (robots' barcodes dropped).
ImportedLog importMrclam(const std::filesystem::path& dir, const MrclamOptions& opt = {});

struct VictoriaParkOptions {
  double dt = 0.1;  ///< the file has no time: step k gets t = (k + 1) dt, unless deadReckoning is given
  /// aa3_dr.mat (time [ms], speed [m/s], steering [rad]): the steps get the times at which this dead
  /// reckoning had travelled as far as the graph's odometry (arc_length_timing.hpp), in s of the dataset's clock.
  std::filesystem::path deadReckoning;
  /// aa3_gpsx.mat (timeGps [ms], Lo_m east, La_m north [m]) -> ImportedLog::reference (x east, y north, yaw 0).
  std::filesystem::path gps;
  double wheelbase = 2.83;      ///< L (info.txt), m
  double encoderOffset = 0.76;  ///< H: the speed encoder's offset from the rear axle's centre (info.txt), m
};
/// iSAM-style victoria_park text graph: ODOMETRY i j ... / LANDMARK i l x y ...; with the dataset's MATLAB
/// originals the steps are timed and the GPS read.
ImportedLog importVictoriaPark(const std::filesystem::path& file, const VictoriaParkOptions& opt = {});

}  // namespace amr::io
