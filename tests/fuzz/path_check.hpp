// Shared by fuzz_planner and fuzz_plan_line: a planned path checked by integrating its segments
// independently (own Simpson quadrature of the extended Dubins model with direction, docs of planner/segment.hpp:
// dx/du = d cos psi, dy/du = d sin psi, dpsi/du = d (kappa_start + sigma u)), not with the
// planner's Fresnel closed forms: the path starts at the start pose, every segment ends where the
// next one starts, the last one ends at the goal (position and heading mod 2 pi) within the
// tolerance, the lengths are non-negative and sum to the reported length, the types are what
// their curvature says, and |kappa| <= kappa_max, |sigma| <= sigma_max all along.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "fuzz_support.hpp"
#include "ztrack/planner/segment.hpp"

namespace ztrack_fuzz {

struct PathPose {
  double x, y, psi;
};

/// The most integration steps spent on one segment: 400 rad of turning at 0.01 rad per step.
constexpr double kRadPerStep = 0.01;
constexpr double kMaxSteps = 40000.0;

/// Whether integrate_segment can integrate s within its step budget (turning <= 400 rad). A
/// segment that turns more (a clothoid of a huge kappa_max / sigma_max winding millions of
/// times) is beyond this oracle: its end heading is still checked (closed form), its end
/// position is not (open finding 5, docs/fuzzing.md).
inline bool integrable(const ztrack::planner::Segment<double>& s) {
  const double k0 = s.kappa_start_per_m, sg = s.sigma_per_m2, L = s.length_m;
  return std::max(std::fabs(k0), std::fabs(k0 + sg * L)) * L / kRadPerStep <= kMaxSteps;
}

/// End of one segment by Simpson's rule on the heading's closed form, steps of at most 0.01 rad
/// of turning (and at least 4): the error per metre is about (0.01)^4 / 2880 = 3.5e-12, far
/// inside check_path's 1e-7 tolerance. The turning delta(u) = psi(u) - psi0 is integrated in the
/// segment's own frame and rotated by psi0 once, so a huge start heading costs one slow argument
/// reduction (glibc's __branred), not one per step, and loses no digits of delta.
inline PathPose integrate_segment(const ztrack::planner::Segment<double>& s) {
  const double d = s.direction < 0 ? -1.0 : 1.0;
  const double L = s.length_m;
  const double k0 = s.kappa_start_per_m, sg = s.sigma_per_m2;
  const double turn = std::max(std::fabs(k0), std::fabs(k0 + sg * L)) * L;
  const int n = static_cast<int>(std::min(kMaxSteps, std::max(4.0, std::ceil(turn / kRadPerStep))));
  const double h = L / n;
  const double psi0 = s.start.psi_rad;
  // delta(u) is known in closed form (a polynomial); the position is what is integrated.
  auto delta = [&](double u) { return d * (k0 * u + 0.5 * sg * u * u); };
  double cx = 0.0, cy = 0.0;  // sum of the Simpson weights times cos / sin of delta
  for (int i = 0; i < n; ++i) {
    const double u = i * h;
    const double a = delta(u), b = delta(u + 0.5 * h), c = delta(u + h);
    cx += std::cos(a) + 4.0 * std::cos(b) + std::cos(c);
    cy += std::sin(a) + 4.0 * std::sin(b) + std::sin(c);
  }
  const double lx = d * h / 6.0 * cx, ly = d * h / 6.0 * cy;
  const double c0 = std::cos(psi0), s0 = std::sin(psi0);
  return {s.start.x_m + c0 * lx - s0 * ly, s.start.y_m + s0 * lx + c0 * ly, psi0 + delta(L)};
}

/// Angle difference a - b wrapped to [-pi, pi].
inline double angle_diff(double a, double b) {
  const double two_pi = 6.283185307179586;
  double r = std::fmod(a - b, two_pi);
  if (r > 3.141592653589793) r -= two_pi;
  if (r < -3.141592653589793) r += two_pi;
  return r;
}

/// Checks a returned path from start to goal under (kappa_max, sigma_max), whose CC circle has
/// radius r_m; forward_only for CC-Dubins. Tolerances: 1e-7 of the problem's scale (coordinates,
/// r, path length) in position (the quadrature and the planner's roundoff are ~1e-11 of it), plus the
/// rounding large headings carry.
template <class Path>
void check_path(const Path& path, const PathPose& start, const PathPose& goal, double kappa_max, double sigma_max,
                double r_m, bool forward_only) {
  // An empty path is right when the goal is the start within the tolerance (checked at the end).
  const double scale = 1.0 + std::max({std::fabs(start.x), std::fabs(start.y), std::fabs(goal.x), std::fabs(goal.y)}) +
                       1.0 / kappa_max + r_m + path.length_m();
  const double psi_scale = 1.0 + std::fabs(start.psi) + std::fabs(goal.psi);
  const double tol_pos = 1e-7 * scale + 1e-12 * psi_scale * scale;
  const double tol_psi = 1e-7 * psi_scale + 1e-9 * kappa_max * path.length_m();
  PathPose at = start;
  bool at_known = true;  // false after a segment beyond integrate_segment's budget
  double total = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto& s = path[i];
    ZT_FUZZ_CHECK(std::isfinite(s.length_m) && s.length_m >= 0.0, "segment %zu length %g", i, s.length_m);
    ZT_FUZZ_CHECK(s.direction == 1 || (!forward_only && s.direction == -1), "segment %zu direction %d", i, s.direction);
    ZT_FUZZ_CHECK((!at_known || (std::fabs(s.start.x_m - at.x) <= tol_pos && std::fabs(s.start.y_m - at.y) <= tol_pos)) &&
                      std::fabs(angle_diff(s.start.psi_rad, at.psi)) <= tol_psi,
                  "segment %zu starts at (%.9g, %.9g, %.9g), previous ends at (%.9g, %.9g, %.9g)", i, s.start.x_m,
                  s.start.y_m, s.start.psi_rad, at.x, at.y, at.psi);
    const double k1 = s.kappa_start_per_m + s.sigma_per_m2 * s.length_m;
    const double ktol = 1e-9 * (1.0 + kappa_max);
    ZT_FUZZ_CHECK(std::fabs(s.kappa_start_per_m) <= kappa_max + ktol && std::fabs(k1) <= kappa_max + ktol,
                  "segment %zu curvature %g .. %g beyond %g", i, s.kappa_start_per_m, k1, kappa_max);
    ZT_FUZZ_CHECK(std::fabs(s.sigma_per_m2) <= sigma_max * (1.0 + 1e-9), "segment %zu sharpness %g beyond %g", i,
                  s.sigma_per_m2, sigma_max);
    using T = ztrack::planner::SegmentType;
    ZT_FUZZ_CHECK(s.type != T::Line || (s.kappa_start_per_m == 0.0 && s.sigma_per_m2 == 0.0), "segment %zu: a curved line",
                  i);
    ZT_FUZZ_CHECK(s.type != T::Arc || s.sigma_per_m2 == 0.0, "segment %zu: an arc with sharpness", i);
    at_known = integrable(s);
    at = integrate_segment(s);
    // The start pose of the next segment is the planner's; continue from it (no drift build-up).
    total += s.length_m;
  }
  ZT_FUZZ_CHECK(std::fabs(total - path.length_m()) <= 1e-12 * (1.0 + total), "length %g, segments sum %g",
                path.length_m(), total);
  ZT_FUZZ_CHECK(!at_known || (std::fabs(at.x - goal.x) <= tol_pos && std::fabs(at.y - goal.y) <= tol_pos),
                "path ends at (%.12g, %.12g), goal (%.12g, %.12g), tolerance %g", at.x, at.y, goal.x, goal.y, tol_pos);
  ZT_FUZZ_CHECK(std::fabs(angle_diff(at.psi, goal.psi)) <= tol_psi, "path ends at heading %.12g, goal %.12g", at.psi,
                goal.psi);
  if (path.size() > 0) {
    const auto& first = path[0];
    const auto& last = path[path.size() - 1];
    ZT_FUZZ_CHECK(first.kappa_start_per_m == 0.0, "path starts with curvature %g", first.kappa_start_per_m);
    const double k_end = last.kappa_start_per_m + last.sigma_per_m2 * last.length_m;
    ZT_FUZZ_CHECK(std::fabs(k_end) <= 1e-9 * (1.0 + kappa_max), "path ends with curvature %g", k_end);
  }
}

}  // namespace ztrack_fuzz
