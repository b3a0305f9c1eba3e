#pragma once
// A scoped cap on the size of any single heap allocation made by this thread, for third-party
// deserialisers that allocate whatever length a damaged file declares before reading a byte of it
// (MRPT's CArchive: `in >> N; v.resize(N);`, so a flipped length byte asks for gigabytes). Inside the
// scope an allocation above the cap throws std::bad_alloc, which the reader reports as bad input.
//
// The cap follows from the input: a length-prefixed array is filled from the file, so it cannot need
// more than the bytes the file holds (a plain file: its size; gzip: 1032 x its size, deflate's largest
// ratio), times a small factor for types that are larger in memory than on disk, plus a floor for the
// default buffers objects make when they are constructed.
//
// It works by replacing the global operator new/delete (every form, over malloc / aligned_alloc and free) and
// mrpt::aligned_malloc/aligned_calloc (what MRPT's aligned vectors allocate through) in every program
// that links this file: outside a scope they behave as the defaults.
#include <cstddef>
#include <filesystem>

namespace amr {

class AllocationLimit {
 public:
  /// Caps every single allocation of this thread at `maxBytes` until destroyed (scopes nest: the
  /// smaller cap wins).
  explicit AllocationLimit(std::size_t maxBytes);
  ~AllocationLimit();
  AllocationLimit(const AllocationLimit&) = delete;
  AllocationLimit& operator=(const AllocationLimit&) = delete;

  /// The cap for deserialising `file` (plain or gzip, told by its magic bytes), as explained above.
  static std::size_t forInput(const std::filesystem::path& file);
  /// The cap in force on this thread (SIZE_MAX when none).
  static std::size_t current();
  /// How many allocations a cap has refused on this thread so far (a deserialiser may wrap the
  /// std::bad_alloc in an exception of its own; this tells the caller what happened).
  static std::size_t refusals();

 private:
  std::size_t previous_;
};

}  // namespace amr
