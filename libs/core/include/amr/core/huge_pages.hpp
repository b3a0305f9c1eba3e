#pragma once
// Full-grid buffers on transparent huge pages. On a fresh page every first touch of 4 kB costs a page fault
// (15-25 us each on the project's VMs, more than the work done on the page); madvise(MADV_HUGEPAGE) lets the
// kernel back the buffer with 2 MB pages, one fault per 512 small ones. The buffer is reserved first (no
// page touched), advised, then filled.
#include <cstddef>
#include <vector>

namespace amr {

/// Advises the kernel to back the 2 MB-aligned interior of [p, p + bytes) with huge pages (no-op when the
/// range holds no whole huge page or the kernel refuses).
void adviseHugePages(const void* p, size_t bytes);

/// v = n copies of value; when v must grow, its new storage is advised for huge pages before it is touched.
template <class T>
void assignHuge(std::vector<T>& v, size_t n, const T& value) {
  if (v.capacity() < n) {
    std::vector<T>().swap(v);
    v.reserve(n);
    adviseHugePages(v.data(), n * sizeof(T));
  }
  v.assign(n, value);
}

/// A vector of n copies of value on huge pages (see assignHuge).
template <class T>
std::vector<T> hugeVector(size_t n, const T& value = T()) {
  std::vector<T> v;
  assignHuge(v, n, value);
  return v;
}

}  // namespace amr
