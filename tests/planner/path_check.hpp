// Test helpers for planned paths: an independent RK4 integration of the extended Dubins model
// (eq:extended_dubins, in arc length: x' = cos psi, y' = sin psi, psi' = kappa, kappa' = sigma)
// driven only by each segment's length and sharpness, plus structural checks of a CcPath.
#pragma once

#include <cmath>
#include <cstddef>

#include "ztrack/planner/segment_eval.hpp"

namespace ztrack_test {

struct State {
  long double x, y, psi, kappa;
};

/// RK4 over one segment of length len with constant sharpness sigma, step <= h.
inline State rk4_segment(State s, long double len, long double sigma, long double h) {
  if (len <= 0.0L) return s;
  const long double n = std::ceil(len / h);
  const int steps = static_cast<int>(n);
  const long double dt = len / n;
  auto f = [sigma](const State& q, State& d) {
    d.x = std::cos(q.psi);
    d.y = std::sin(q.psi);
    d.psi = q.kappa;
    d.kappa = sigma;
  };
  for (int i = 0; i < steps; ++i) {
    State k1, k2, k3, k4, t;
    f(s, k1);
    t = {s.x + 0.5L * dt * k1.x, s.y + 0.5L * dt * k1.y, s.psi + 0.5L * dt * k1.psi, s.kappa + 0.5L * dt * k1.kappa};
    f(t, k2);
    t = {s.x + 0.5L * dt * k2.x, s.y + 0.5L * dt * k2.y, s.psi + 0.5L * dt * k2.psi, s.kappa + 0.5L * dt * k2.kappa};
    f(t, k3);
    t = {s.x + dt * k3.x, s.y + dt * k3.y, s.psi + dt * k3.psi, s.kappa + dt * k3.kappa};
    f(t, k4);
    s.x += dt / 6.0L * (k1.x + 2.0L * k2.x + 2.0L * k3.x + k4.x);
    s.y += dt / 6.0L * (k1.y + 2.0L * k2.y + 2.0L * k3.y + k4.y);
    s.psi += dt / 6.0L * (k1.psi + 2.0L * k2.psi + 2.0L * k3.psi + k4.psi);
    s.kappa += dt / 6.0L * (k1.kappa + 2.0L * k2.kappa + 2.0L * k3.kappa + k4.kappa);
  }
  return s;
}

/// Sharpness the model integrates for a segment (lines and arcs have none).
template <class S>
long double model_sigma(const ztrack::planner::Segment<S>& seg) {
  return seg.type == ztrack::planner::SegmentType::Clothoid ? static_cast<long double>(seg.sigma_per_m2) : 0.0L;
}

/// Angle difference wrapped to [-pi, pi].
inline double angle_diff(long double a, long double b) {
  const long double tp = 6.283185307179586476925286766559005768L;
  long double d = std::fmod(a - b, tp);
  if (d > tp / 2) d -= tp;
  if (d < -tp / 2) d += tp;
  return static_cast<double>(d);
}

}  // namespace ztrack_test
