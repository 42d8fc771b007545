// A seeded random source for the core tests, uniform rotations included.
//
//   SeededRandom rng(/*default_seed=*/2);   // the seed is printed with every failure
//   for (int i = 0; i < kRandomSamples; ++i) { Quaternion q = rng.Rotation(); ... }
//
// The seed is fixed per test so runs are reproducible; set ORIENT_TEST_SEED=<n> to run
// with another one. While a SeededRandom is alive, every failure in its scope prints
// "random seed <n>" (a ::testing::ScopedTrace), so a failing sample can be replayed.
#ifndef ORIENT_TESTS_TESTING_RANDOM_H_
#define ORIENT_TESTS_TESTING_RANDOM_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>

#include "gtest/gtest.h"
#include "orient/core/quaternion.h"

namespace orient::testing {

// Samples per randomised check (thousands of random rotations, as docs/conventions.md §3 promises).
inline constexpr int kRandomSamples = 2000;

class SeededRandom {
 public:
  explicit SeededRandom(uint64_t default_seed)
      : seed_(SeedFromEnvironmentOr(default_seed)),
        engine_(seed_),
        trace_(__FILE__, __LINE__,
               "random seed " + std::to_string(seed_) +
                   " (rerun with ORIENT_TEST_SEED=" + std::to_string(seed_) + ")") {}

  SeededRandom(const SeededRandom&) = delete;
  SeededRandom& operator=(const SeededRandom&) = delete;

  uint64_t seed() const { return seed_; }

  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(engine_);
  }
  // Uniform integer in [lo, hi].
  int UniformInt(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine_); }
  bool Coin() { return UniformInt(0, 1) == 1; }
  double Sign() { return Coin() ? 1.0 : -1.0; }

  // A rotation uniform on SO(3) (Shoemake 1992), as (w, x, y, z), unit, either sign.
  std::array<double, 4> RotationWxyz() {
    const double u1 = Uniform(0, 1), u2 = Uniform(0, 1), u3 = Uniform(0, 1);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    std::array<double, 4> q = {a * std::sin(2 * M_PI * u2), a * std::cos(2 * M_PI * u2),
                               b * std::sin(2 * M_PI * u3), b * std::cos(2 * M_PI * u3)};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& c : q) c /= n;
    return q;
  }
  Quaternion Rotation() {
    const auto q = RotationWxyz();
    return Quaternion::FromUnitWxyzUnchecked(q[0], q[1], q[2], q[3]);
  }

  // A unit vector uniform on the sphere.
  std::array<double, 3> UnitVector() {
    const double z = Uniform(-1, 1), phi = Uniform(0, 2 * M_PI);
    const double r = std::sqrt(1 - z * z);
    return {r * std::cos(phi), r * std::sin(phi), z};
  }

 private:
  static uint64_t SeedFromEnvironmentOr(uint64_t default_seed) {
    const char* env = std::getenv("ORIENT_TEST_SEED");
    if (env != nullptr && *env != '\0') return std::strtoull(env, nullptr, 10);
    return default_seed;
  }

  uint64_t seed_;
  std::mt19937_64 engine_;
  ::testing::ScopedTrace trace_;
};

}  // namespace orient::testing

#endif  // ORIENT_TESTS_TESTING_RANDOM_H_
