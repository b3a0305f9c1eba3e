// Streaming reader of MRPT rawlogs (both layouts), plain or gzipped.
// The file is read through a small zlib stream that counts the bytes each object consumes, so a
// clean end of file (no byte of a new object) is told apart from damage (an object cut short).
#include "amr/io/rawlog_reader.hpp"

#include <zlib.h>

#include <iostream>
#include <set>
#include <utility>
#include <mrpt/io/CStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CActionRobotMovement3D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/datetime.h>

#include "amr/core/allocation_limit.hpp"
#include "amr/core/error.hpp"

namespace amr::io {

namespace {

class CountingGzStream : public ::mrpt::io::CStream {
 public:
  explicit CountingGzStream(const std::string& file) : gz_(gzopen(file.c_str(), "rb")) {
    if (gz_) gzbuffer(gz_, 1 << 17);
  }
  ~CountingGzStream() override {
    if (gz_) gzclose(gz_);
  }
  bool ok() const { return gz_ != nullptr; }
  size_t Read(void* buf, size_t n) override {
    size_t done = 0;
    auto* p = static_cast<char*>(buf);
    while (done < n) {
      const unsigned chunk = unsigned(std::min<size_t>(n - done, 1u << 30));
      const int r = gzread(gz_, p + done, chunk);
      if (r < 0) {
        int err = 0;
        error_ = gzerror(gz_, &err);
        break;
      }
      if (r == 0) break;
      done += size_t(r);
    }
    pos_ += done;
    return done;
  }
  size_t Write(const void*, size_t) override { return 0; }
  uint64_t Seek(int64_t, ::mrpt::io::CStream::TSeekOrigin) override { return pos_; }
  uint64_t getTotalBytesCount() const override { return 0; }
  uint64_t getPosition() const override { return pos_; }
  const std::string& error() const { return error_; }

 private:
  gzFile gz_;
  uint64_t pos_ = 0;
  std::string error_;
};

Pose2 toPose2(const mrpt::poses::CPose2D& p) { return {p.x(), p.y(), wrapAngle(p.phi())}; }
Pose2 toPose2(const mrpt::poses::CPose3D& p) { return {p.x(), p.y(), wrapAngle(p.yaw())}; }

double toSeconds(mrpt::Clock::time_point t) {
  if (t == INVALID_TIMESTAMP) return 0;
  return mrpt::Clock::toDouble(t);
}

RangeScan convertScan(const mrpt::obs::CObservation2DRangeScan& o) {
  RangeScan s;
  s.t = toSeconds(o.timestamp);
  s.sensorPose = toPose2(o.sensorPose);
  const size_t n = o.getScanSize();
  // MRPT's convention (CSinCosLookUpTableFor2DScans): beam i at -aperture/2 + i * aperture/(n-1)
  // when rightToLeft, mirrored otherwise.
  const double inc = n > 1 ? o.aperture / double(n - 1) : 0.0;
  s.angleStart = o.rightToLeft ? -0.5 * o.aperture : 0.5 * o.aperture;
  s.angleIncrement = o.rightToLeft ? inc : -inc;
  s.maxRange = o.maxRange;
  s.rangeStd = o.stdError;
  s.ranges.resize(n);
  s.valid.resize(n);
  for (size_t i = 0; i < n; ++i) {
    s.ranges[i] = o.getScanRange(i);
    s.valid[i] = o.getScanRangeValidity(i) ? 1 : 0;
  }
  return s;
}

RangeBearingScan convertBearing(const mrpt::obs::CObservationBearingRange& o) {
  RangeBearingScan s;
  s.t = toSeconds(o.timestamp);
  s.sensorPose = toPose2(o.sensorLocationOnRobot);
  s.rangeStd = o.sensor_std_range;
  s.bearingStd = o.sensor_std_yaw;
  s.maxRange = o.maxSensorDistance;
  s.fieldOfView = o.fieldOfView_yaw;
  // With validCovariances MRPT stores one covariance (range, yaw, pitch) per measurement and no sensor sigmas.
  if (o.validCovariances) s.rangeStd = s.bearingStd = 0;
  for (const auto& m : o.sensedData) {
    RangeBearing b{m.landmarkID, m.range, m.yaw, std::nullopt};
    b.elevation = m.pitch;
    if (o.validCovariances) b.covariance = m.covariance.asEigen().block<2, 2>(0, 0);
    s.items.push_back(b);
  }
  return s;
}

}  // namespace

struct RawlogReader::Impl {
  std::string file;
  RawlogReaderOptions opt;
  std::unique_ptr<CountingGzStream> stream;
  std::unique_ptr<mrpt::serialization::CArchive> arch;
  size_t steps = 0, objects = 0;
  size_t allocationCap = 0;  // AllocationLimit::forInput(file): no object may declare more
  bool truncated = false, ended = false;
  // Observation-only layout state.
  mrpt::serialization::CSerializable::Ptr pending;
  std::optional<mrpt::poses::CPose2D> lastOdometry;
  std::set<std::string> labels;  // sensors seen in the open obs-layout group

  /// Next object, or nullptr at a clean end. Damage: BadInput, or nullptr + warning if allowed.
  mrpt::serialization::CSerializable::Ptr readObject() {
    if (pending) return std::exchange(pending, nullptr);
    if (ended) return nullptr;
    const uint64_t before = stream->getPosition();
    const size_t refusedBefore = AllocationLimit::refusals();
    try {
      mrpt::serialization::CSerializable::Ptr obj;
      AllocationLimit cap(allocationCap);
      *arch >> obj;
      ++objects;
      return obj;
    } catch (const std::exception& e) {
      ended = true;
      const bool clean = stream->getPosition() == before && stream->error().empty();
      if (clean) return nullptr;
      std::string what = "damaged, truncated or unreadable rawlog object #" + std::to_string(objects) + " (byte " +
                         std::to_string(before) + ")";
      if (AllocationLimit::refusals() != refusedBefore) {
        what += ": it declares a length larger than the file can hold (over " + std::to_string(allocationCap >> 20) +
                " MiB)";
      } else if (!stream->error().empty()) {
        what += ": " + stream->error();
      } else {
        // MRPT's reason (an object cut short, or a class it does not know).
        std::string m = e.what();
        const auto msg = m.find("Message:");
        if (msg != std::string::npos) m = m.substr(msg + 8);
        m = m.substr(m.find_first_not_of(" \t") == std::string::npos ? 0 : m.find_first_not_of(" \t"));
        m = m.substr(0, m.find('\n'));
        what += ": " + m;
      }
      if (!opt.allowTruncated) throwBadInput(file, what + " (use --allow-truncated to keep what precedes)");
      std::cerr << "warning: " << file << ": " << what << "; keeping the " << steps << " steps before it\n";
      truncated = true;
      return nullptr;
    }
  }

  void addObservation(const mrpt::obs::CObservation::Ptr& o, RawlogStep& step) {
    if (auto s = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(o)) {
      step.scans.push_back(convertScan(*s));
      if (step.t == 0) step.t = step.scans.back().t;
    } else if (auto b = std::dynamic_pointer_cast<mrpt::obs::CObservationBearingRange>(o)) {
      step.landmarks.push_back(convertBearing(*b));
      if (step.t == 0) step.t = step.landmarks.back().t;
    }
  }
};

RawlogReader::RawlogReader(const std::filesystem::path& file, RawlogReaderOptions opt)
    : impl_(std::make_unique<Impl>()) {
  impl_->file = file.string();
  impl_->opt = opt;
  if (!std::filesystem::is_regular_file(file)) throwBadInput(impl_->file, "cannot open rawlog (no such file)");
  impl_->stream = std::make_unique<CountingGzStream>(impl_->file);
  if (!impl_->stream->ok()) throwBadInput(impl_->file, "cannot open rawlog");
  impl_->arch = mrpt::serialization::archiveUniquePtrFrom(*impl_->stream);
  impl_->allocationCap = AllocationLimit::forInput(file);
}

RawlogReader::~RawlogReader() = default;
RawlogReader::RawlogReader(RawlogReader&&) noexcept = default;

bool RawlogReader::next(RawlogStep& step) {
  using namespace mrpt::obs;
  auto& d = *impl_;
  step = RawlogStep{};
  d.labels.clear();
  bool any = false;
  while (true) {
    auto obj = d.readObject();
    if (!obj) break;
    if (auto acts = std::dynamic_pointer_cast<CActionCollection>(obj)) {
      if (any) {  // an obs-layout group is open: the action starts the next step
        d.pending = obj;
        break;
      }
      any = true;
      if (auto mv = acts->getBestMovementEstimation()) {
        OdometryIncrement inc;
        if (mv->poseChange) {
          mrpt::poses::CPose2D mean;
          mrpt::math::CMatrixDouble33 cov;
          mv->poseChange->getCovarianceAndMean(cov, mean);
          inc.delta = toPose2(mean);
          if (std::dynamic_pointer_cast<mrpt::poses::CPosePDFGaussian>(mv->poseChange.get_ptr()) ||
              cov.norm() > 0)
            inc.covariance = Eigen::Matrix3d(cov.asEigen());
        } else {
          inc.delta = toPose2(mv->rawOdometryIncrementReading);
        }
        step.odometry = inc;
        step.t = toSeconds(mv->timestamp);
      } else if (auto mv3 = acts->getActionByClass<CActionRobotMovement3D>()) {
        // A 3-D movement: its planar part (x, y, yaw; covariance rows/cols 0, 1, 3).
        OdometryIncrement inc;
        const auto& pdf = mv3->poseChange;
        inc.delta = toPose2(pdf.mean);
        inc.outOfPlane = {pdf.mean.z(), pdf.mean.pitch(), pdf.mean.roll()};
        Eigen::Matrix3d c;
        const int idx[3] = {0, 1, 3};
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) c(i, j) = pdf.cov(idx[i], idx[j]);
        if (c.norm() > 0) inc.covariance = c;
        step.odometry = inc;
        step.t = toSeconds(mv3->timestamp);
      }
      // The sensory frame that pairs with the action.
      auto sfObj = d.readObject();
      if (!sfObj) break;
      if (auto sf = std::dynamic_pointer_cast<CSensoryFrame>(sfObj)) {
        double tObs = 0;
        for (const auto& o : *sf) {
          d.addObservation(o, step);
          if (tObs == 0 && o) tObs = toSeconds(o->timestamp);
        }
        if (tObs != 0) step.t = tObs;
      } else {
        d.pending = sfObj;
      }
      break;
    }
    if (auto sf = std::dynamic_pointer_cast<CSensoryFrame>(obj)) {  // SF without an action
      if (any) {
        d.pending = obj;
        break;
      }
      any = true;
      for (const auto& o : *sf) d.addObservation(o, step);
      break;
    }
    if (auto odo = std::dynamic_pointer_cast<CObservationOdometry>(obj)) {
      if (any) {  // the next odometry reading closes this group
        d.pending = obj;
        break;
      }
      any = true;
      step.t = toSeconds(odo->timestamp);
      if (d.lastOdometry) {
        OdometryIncrement inc;
        inc.delta = toPose2(odo->odometry - *d.lastOdometry);
        step.odometry = inc;
      }
      d.lastOdometry = odo->odometry;
      continue;
    }
    if (auto o = std::dynamic_pointer_cast<CObservation>(obj)) {
      // Without odometry between them, a second observation from the same sensor starts a new step.
      if (any && !d.labels.insert(o->sensorLabel).second) {
        d.pending = obj;
        break;
      }
      any = true;
      d.addObservation(o, step);
      continue;
    }
    // Other serializable objects (e.g. maps stored in a rawlog) are skipped.
  }
  if (!any) return false;
  ++d.steps;
  return true;
}

size_t RawlogReader::stepsRead() const { return impl_->steps; }
bool RawlogReader::truncated() const { return impl_->truncated; }

std::vector<RawlogStep> readRawlog(const std::filesystem::path& file, RawlogReaderOptions opt) {
  RawlogReader r(file, opt);
  std::vector<RawlogStep> out;
  RawlogStep s;
  while (r.next(s)) out.push_back(std::move(s));
  return out;
}

}  // namespace amr::io
