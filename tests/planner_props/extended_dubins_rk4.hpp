// Test support: independent fine RK4 integration of the extended Dubins model
// (eq:extended_dubins) in arc length (d/dt = v d/ds, v = 1):
//     x' = cos psi, y' = sin psi, psi' = kappa, kappa' = sigma
// over one segment, from its stated start pose and start curvature, with the core's
// model::rk4_step and ExtendedDubinsModel. Knows nothing of Fresnel integrals or the
// planner's closed forms.
#pragma once

#include <algorithm>
#include <cmath>

#include "ztrack/math/pose.hpp"
#include "ztrack/model/extended_dubins.hpp"
#include "ztrack/model/rk4.hpp"

namespace ztrack_test {

struct DubinsState {
  double x, y, psi, kappa;
};

/// Number of RK4 steps used for a segment: at least min_steps, and fine enough that
/// each step turns the heading by at most 0.004 rad (so the global error is ~1e-11 m).
inline int rk4_steps(double length_m, double kappa0, double sigma, int min_steps) {
  const double k_max = std::max(std::fabs(kappa0), std::fabs(kappa0 + sigma * length_m));
  const double turn = k_max * length_m + std::sqrt(std::fabs(sigma)) * length_m;
  const int n = static_cast<int>(std::ceil(turn / 0.004));
  return std::max(min_steps, n);
}

/// End state after integrating a segment of `length_m` from `start` (curvature kappa0,
/// constant sharpness sigma per metre) with n RK4 steps.
inline DubinsState rk4_segment(const ztrack::Pose2<double>& start, double kappa0, double sigma, double length_m,
                               int n) {
  if (n <= 0 || length_m <= 0.0) return {start.x_m, start.y_m, start.psi_rad, kappa0};
  // The core model in time at v = 1 m/s, so that sigma_t = sigma_s (NOTES erratum 3).
  const ztrack::model::ExtendedDubinsModel<double> f{1.0, sigma};
  ztrack::model::ExtendedDubinsStateVec<double> q(start.x_m, start.y_m, start.psi_rad, kappa0);
  const double h = length_m / n;
  for (int i = 0; i < n; ++i) q = ztrack::model::rk4_step(f, q, h);
  return {q(0), q(1), q(2), q(3)};
}

}  // namespace ztrack_test
