// One fuzz binary: libFuzzer's entry point for the parser AMR_FUZZ_TARGET (see CMakeLists.txt).
#include <cstddef>
#include <cstdint>

namespace amr::fuzz {
int parse(const char* target, const uint8_t* data, size_t size);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return amr::fuzz::parse(AMR_FUZZ_TARGET, data, size);
}
