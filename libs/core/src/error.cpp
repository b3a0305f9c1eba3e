#include "amr/core/error.hpp"

namespace amr {

void throwBadInput(const std::string& file, const std::string& what) {
  throw BadInput(file + ": " + what);
}

void throwBadInput(const std::string& file, long line, const std::string& what) {
  throw BadInput(file + ":" + std::to_string(line) + ": " + what);
}

}  // namespace amr
