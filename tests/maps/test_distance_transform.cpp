#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "amr/maps/distance_transform.hpp"

using namespace amr::maps;

namespace {
std::vector<uint8_t> randomSeeds(int w, int h, double density, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution b(density);
  std::vector<uint8_t> s(size_t(w) * h);
  for (auto& v : s) v = b(rng);
  return s;
}
}  // namespace

// The EDT is exact: equal to brute force over every seed, on several sizes and densities.
TEST(DistanceTransform, ExactAgainstBruteForce) {
  for (auto [w, h, dens, seed] : {std::tuple{37, 23, 0.02, 1u}, {64, 64, 0.001, 2u}, {5, 91, 0.1, 3u}, {50, 1, 0.1, 4u}}) {
    const auto seeds = randomSeeds(w, h, dens, seed);
    const auto df = euclideanDistanceTransform(seeds, w, h, true);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        double best = INFINITY;
        for (int sr = 0; sr < h; ++sr)
          for (int sc = 0; sc < w; ++sc)
            if (seeds[size_t(sr) * w + sc]) best = std::min(best, std::hypot(double(c - sc), double(r - sr)));
        const size_t i = size_t(r) * w + c;
        if (std::isinf(best)) {
          EXPECT_TRUE(std::isinf(df.dist[i]));
          EXPECT_EQ(df.nearest[i], -1);
          continue;
        }
        ASSERT_NEAR(df.dist[i], best, 1e-4) << w << "x" << h << " at " << c << "," << r;
        const int n = df.nearest[i];
        ASSERT_GE(n, 0);
        EXPECT_TRUE(seeds[size_t(n)]);
        EXPECT_NEAR(std::hypot(double(c - n % w), double(r - n / w)), best, 1e-4);
      }
  }
}

TEST(DistanceTransform, InflateIsDiscOfRadius) {
  OccupancyGrid g(41, 41, 0.1, {}, OccupancyGrid::kFree);
  g.at(20, 20) = OccupancyGrid::kOccupied;
  const auto c = inflate(g, 0.5);
  for (int r = 0; r < 41; ++r)
    for (int col = 0; col < 41; ++col) {
      const bool inside = std::hypot(col - 20.0, r - 20.0) <= 5.0 + 1e-9;
      EXPECT_EQ(c.isOccupied(col, r), inside) << col << "," << r;
    }
  // Unknown cells inflate unless told otherwise.
  OccupancyGrid u(21, 1, 0.1, {}, OccupancyGrid::kFree);
  u.at(0, 0) = OccupancyGrid::kUnknown;
  EXPECT_TRUE(inflate(u, 0.2, true).isOccupied(2, 0));
  EXPECT_FALSE(inflate(u, 0.2, false).isOccupied(2, 0));
  EXPECT_TRUE(inflate(u, 0.2, false).isUnknown(0, 0));
}
