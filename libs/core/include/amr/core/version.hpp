#pragma once
namespace amr {
/// The toolkit's version, e.g. "0.1.0" (from the top-level CMake project()).
const char* version();
}  // namespace amr
