#include "amr/core/allocation_limit.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>

namespace {
thread_local std::size_t tlCap = SIZE_MAX;
thread_local std::size_t tlRefusals = 0;

[[noreturn]] void refuse() {
  ++tlRefusals;
  throw std::bad_alloc();
}

constexpr std::size_t kFloor = std::size_t(32) << 20;  // default buffers of freshly constructed objects
constexpr std::size_t kExpansion = 4;                  // in-memory size over on-disk size (float -> double)
constexpr std::size_t kDeflateRatio = 1032;            // deflate's largest compression ratio

void* allocate(std::size_t n) {
  if (n > tlCap) refuse();
  for (;;) {
    if (void* p = std::malloc(n ? n : 1)) return p;
    const std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

void* allocateNoThrow(std::size_t n) noexcept {
  try {
    return allocate(n);
  } catch (...) {
    return nullptr;
  }
}

/// Over-aligned types (MRPT's observations hold Eigen members): aligned_alloc wants a multiple of the alignment.
void* allocateAligned(std::size_t n, std::align_val_t al) {
  const auto a = std::max(std::size_t(al), sizeof(void*));
  if (n > tlCap) refuse();
  const std::size_t rounded = (std::max<std::size_t>(n, 1) + a - 1) / a * a;
  for (;;) {
    if (void* p = std::aligned_alloc(a, rounded)) return p;
    const std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

void* allocateAlignedNoThrow(std::size_t n, std::align_val_t al) noexcept {
  try {
    return allocateAligned(n, al);
  } catch (...) {
    return nullptr;
  }
}
}  // namespace

namespace amr {

AllocationLimit::AllocationLimit(std::size_t maxBytes) : previous_(tlCap) { tlCap = std::min(tlCap, maxBytes); }
AllocationLimit::~AllocationLimit() { tlCap = previous_; }
std::size_t AllocationLimit::current() { return tlCap; }
std::size_t AllocationLimit::refusals() { return tlRefusals; }

std::size_t AllocationLimit::forInput(const std::filesystem::path& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) return kFloor;
  unsigned char magic[2] = {0, 0};
  std::ifstream(file, std::ios::binary).read(reinterpret_cast<char*>(magic), 2);
  const bool gzip = magic[0] == 0x1f && magic[1] == 0x8b;
  const std::size_t bound = std::size_t(size) * (gzip ? kDeflateRatio : 1);
  return kFloor + kExpansion * bound;
}

}  // namespace amr

// The replaced allocation functions ([new.delete.single], [new.delete.array]), all of them, so that every
// new pairs with a delete of the same family (malloc / aligned_alloc, both released by free).
void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return allocateNoThrow(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return allocateNoThrow(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void* operator new(std::size_t n, std::align_val_t a) { return allocateAligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return allocateAligned(n, a); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocateAlignedNoThrow(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocateAlignedNoThrow(n, a);
}
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

// MRPT's aligned allocator (mrpt/core/aligned_allocator.h), same contract as MRPT's definition (size
// rounded up to a multiple of the alignment, memory released by mrpt::aligned_free = free), plus the cap.
// The definition in the program takes precedence over libmrpt-core's for every MRPT library.
namespace mrpt {
void* aligned_malloc(std::size_t size, std::size_t alignment);
void* aligned_calloc(std::size_t bytes, std::size_t alignment);
void* aligned_malloc(std::size_t size, std::size_t alignment) {
  if (size > tlCap) refuse();
  if (alignment != 0 && size % alignment != 0) size = (size / alignment + 1) * alignment;
  return std::aligned_alloc(alignment, size);
}
void* aligned_calloc(std::size_t bytes, std::size_t alignment) {
  void* p = aligned_malloc(bytes, alignment);
  if (p) std::memset(p, 0, bytes);
  return p;
}
}  // namespace mrpt
