#include "amr/core/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <stdexcept>
#include <system_error>

#include "amr/core/error.hpp"

namespace amr {
namespace fs = std::filesystem;

namespace {
// ".tmp-<pid>-<n>" inserted before the full extension, e.g. map.gridmap.gz -> map.tmp-1-0.gridmap.gz
fs::path tempNameFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const std::string name = target.filename().string();
  const auto dot = name.find('.', 1);
  const std::string stem = dot == std::string::npos ? name : name.substr(0, dot);
  const std::string ext = dot == std::string::npos ? "" : name.substr(dot);
  const std::string tag = ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return target.parent_path() / (stem + tag + ext);
}

void renameOnto(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw std::runtime_error(to.string() + ": cannot write (" + ec.message() + ")");
}
}  // namespace

AtomicFile::AtomicFile(fs::path target, std::ios::openmode mode)
    : target_(std::move(target)), tmp_(tempNameFor(target_)) {
  out_.open(tmp_, mode | std::ios::out | std::ios::trunc);
  if (!out_) throwBadInput(target_.string(), "cannot open for writing");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw std::runtime_error(target_.string() + ": write failed");
  renameOnto(tmp_, target_);
  committed_ = true;
}

AtomicPath::AtomicPath(fs::path target) : target_(std::move(target)), tmp_(tempNameFor(target_)) {}

AtomicPath::~AtomicPath() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void AtomicPath::commit() {
  if (!fs::exists(tmp_)) throw std::runtime_error(target_.string() + ": writer produced no file");
  renameOnto(tmp_, target_);
  committed_ = true;
}

void writeFileAtomically(const fs::path& target, const std::string& content) {
  AtomicFile f(target, std::ios::binary);
  f.stream() << content;
  f.commit();
}

void ensureDirectory(const fs::path& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throwBadInput(dir.string(), "cannot create output directory");
}

}  // namespace amr
