// Test-side pose helpers (host only, standard library): seeded uniform random poses for
// the planner/trajectory property tests and benchmarks, and the wrapped heading difference
// their checks measure.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "ztrack/math/pose.hpp"

namespace ztrack_test {

/// |a - b| wrapped to [0, pi] (radians).
inline double heading_diff_rad(double a_rad, double b_rad) {
  return std::fabs(std::remainder(a_rad - b_rad, 2.0 * M_PI));
}

/// Poses with x, y uniform in [-box_m, box_m] and psi uniform in [-pi, pi), drawn in that
/// order (in double, then rounded to S) from a mt19937_64 seeded with seed.
class RandomPoses {
 public:
  RandomPoses(std::uint64_t seed, double box_m) : rng_(seed), pos_(-box_m, box_m), head_(-M_PI, M_PI) {}

  /// The next pose (three draws: x, y, psi).
  template <class S = double>
  ztrack::Pose2<S> next() {
    const double x = pos_(rng_);
    const double y = pos_(rng_);
    const double psi = head_(rng_);
    return ztrack::Pose2<S>{S(x), S(y), S(psi)};
  }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> pos_;
  std::uniform_real_distribution<double> head_;
};

}  // namespace ztrack_test
