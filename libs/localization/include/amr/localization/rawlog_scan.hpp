#pragma once
// Rawlog scans (amr::io) as the scan model's input.
#include "amr/io/rawlog_reader.hpp"
#include "amr/localization/scan_model.hpp"

namespace amr::localization {

/// The same beams, sensor pose and validity, as a localization Scan.
inline Scan scanFromRawlog(const io::RangeScan& r) {
  Scan s;
  s.t = r.t;
  s.sensorPose = r.sensorPose;
  s.angleStart = r.angleStart;
  s.angleIncrement = r.angleIncrement;
  s.maxRange = r.maxRange;
  s.ranges = r.ranges;
  s.valid = r.valid;
  s.rangeStd = r.rangeStd;
  return s;
}

}  // namespace amr::localization
