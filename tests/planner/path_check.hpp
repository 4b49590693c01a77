// Test helpers for planned paths: an independent RK4 integration of the extended Dubins model
// (eq:extended_dubins, in arc length: x' = cos psi, y' = sin psi, psi' = kappa, kappa' = sigma)
// driven only by each segment's length and sharpness, plus structural checks of a CcPath.
#pragma once

#include <cmath>
#include <cstddef>

#include "ztrack/model/extended_dubins.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/planner/segment_eval.hpp"

namespace ztrack_test {

struct State {
  long double x, y, psi, kappa;
};

/// RK4 over one segment of length len with constant sharpness sigma, step <= h: the core's
/// model::rk4_step of ExtendedDubinsModel in long double at v = 1 (sigma_t = sigma_s).
inline State rk4_segment(State s, long double len, long double sigma, long double h) {
  if (len <= 0.0L) return s;
  const long double n = std::ceil(len / h);
  const int steps = static_cast<int>(n);
  const long double dt = len / n;
  const ztrack::model::ExtendedDubinsModel<long double> f{1.0L, sigma};
  ztrack::model::ExtendedDubinsStateVec<long double> q(s.x, s.y, s.psi, s.kappa);
  for (int i = 0; i < steps; ++i) q = ztrack::model::rk4_step(f, q, dt);
  return {q(0), q(1), q(2), q(3)};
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
