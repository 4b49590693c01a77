// Test support: independent fine RK4 integration of the extended Dubins model
// (eq:extended_dubins) in arc length (d/dt = v d/ds, v = 1):
//     x' = cos psi, y' = sin psi, psi' = kappa, kappa' = sigma
// over one segment, from its stated start pose and start curvature. Knows nothing of
// Fresnel integrals or the planner's closed forms.
#pragma once

#include <algorithm>
#include <cmath>

#include "ztrack/math/pose.hpp"

namespace ztrack_test {

struct DubinsState {
  double x, y, psi, kappa;
};

inline DubinsState dubins_rhs(const DubinsState& q, double sigma) {
  return {std::cos(q.psi), std::sin(q.psi), q.kappa, sigma};
}

inline DubinsState dubins_axpy(const DubinsState& q, double h, const DubinsState& k) {
  return {q.x + h * k.x, q.y + h * k.y, q.psi + h * k.psi, q.kappa + h * k.kappa};
}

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
  DubinsState q{start.x_m, start.y_m, start.psi_rad, kappa0};
  if (n <= 0 || length_m <= 0.0) return q;
  const double h = length_m / n;
  for (int i = 0; i < n; ++i) {
    const DubinsState k1 = dubins_rhs(q, sigma);
    const DubinsState k2 = dubins_rhs(dubins_axpy(q, h / 2, k1), sigma);
    const DubinsState k3 = dubins_rhs(dubins_axpy(q, h / 2, k2), sigma);
    const DubinsState k4 = dubins_rhs(dubins_axpy(q, h, k3), sigma);
    q.x += h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
    q.y += h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y);
    q.psi += h / 6 * (k1.psi + 2 * k2.psi + 2 * k3.psi + k4.psi);
    q.kappa += h / 6 * (k1.kappa + 2 * k2.kappa + 2 * k3.kappa + k4.kappa);
  }
  return q;
}

}  // namespace ztrack_test
