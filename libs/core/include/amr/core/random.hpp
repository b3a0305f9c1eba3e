#pragma once
// Seeded pseudo-random numbers for every random choice of the project (same seed, same sequence on any
// C++ library: mt19937_64 is specified bit for bit, and the conversions below are our own, not the
// implementation-defined std:: distributions).
#include <cmath>
#include <cstdint>
#include <random>

namespace amr {

class Random {
 public:
  explicit Random(uint64_t seed = 1) : gen_(seed) {}
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return double(gen_() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Uniform integer in [0, n) (n > 0), by rejection so there is no modulo bias.
  uint64_t below(uint64_t n) {
    const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t x;
    do x = gen_(); while (x >= limit);
    return x % n;
  }
  /// Standard normal (Box-Muller).
  double normal() {
    if (hasSpare_) {
      hasSpare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 1e-300) u1 = uniform();
    hasSpare_ = true;
    return boxMuller(u1, uniform(), &spare_);
  }
  /// Box-Muller transform: from u1 in (0, 1] and u2 in [0, 1) two independent standard normals, the first
  /// returned, the second stored in `second`.
  static double boxMuller(double u1, double u2, double* second) {
    const double r = std::sqrt(-2.0 * std::log(u1));
    *second = r * std::sin(2.0 * M_PI * u2);
    return r * std::cos(2.0 * M_PI * u2);
  }
  std::mt19937_64& engine() { return gen_; }

 private:
  std::mt19937_64 gen_;
  bool hasSpare_ = false;
  double spare_ = 0;
};

}  // namespace amr
