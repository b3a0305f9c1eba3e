#pragma once
// Full-grid buffers on transparent huge pages. On a fresh page every first touch of 4 kB costs a page fault
// (15-25 us each on the project's VMs, more than the work done on the page); madvise(MADV_HUGEPAGE) lets the
// kernel back the buffer with 2 MB pages, one fault per 512 small ones. Advise memory before it is first
// touched (amr::planning::keepFreedMemory advises the heap it reserves).
#include <cstddef>

namespace amr {

/// Advises the kernel to back the 2 MB-aligned interior of [p, p + bytes) with huge pages (no-op when the
/// range holds no whole huge page or the kernel refuses).
void adviseHugePages(const void* p, size_t bytes);

}  // namespace amr
