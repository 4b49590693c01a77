// Sample routes for the route tests: a valid 3-waypoint route and a seeded generator of
// valid routes spanning each field's range.
#pragma once

#include <cstdint>

#include "ztrack/route/route_codec.hpp"

namespace route_samples {

namespace zr = ztrack::route;

/// The paper's three waypoints with its limits, constant speed 5 m/s, route id 42.
inline zr::RouteRaw paper_route() {
  zr::RouteRaw r{};
  r.route_id = 42;
  r.kappa_max_1e6_per_m = 200000;
  r.sigma_max_1e6_per_m2 = 50000;
  r.speed_mm_s = 5000;
  r.n_waypoints = 3;
  r.waypoints[0] = zr::WaypointRaw{0, 0, 0, 0, 0};
  r.waypoints[1] = zr::WaypointRaw{30000, 5000, -23562, 0, 0};  // 5 pi / 4 wrapped to [-pi, pi]
  r.waypoints[2] = zr::WaypointRaw{50000, 0, 7854, 3000, 0};
  return r;
}

/// Deterministic 32-bit LCG (Numerical Recipes constants).
struct Lcg {
  std::uint32_t s;
  std::uint32_t next() { return s = s * 1664525U + 1013904223U; }
  /// Uniform integer in [lo, hi] (hi - lo < 2^32).
  std::int64_t in(std::int64_t lo, std::int64_t hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1U;
    return lo + static_cast<std::int64_t>(((static_cast<std::uint64_t>(next()) << 32) | next()) % span);
  }
};

/// A valid route with n waypoints; every 4th one takes its fields' extreme values.
inline zr::RouteRaw random_route(Lcg& g, std::uint8_t n) {
  const bool extreme = g.in(0, 3) == 0;
  zr::RouteRaw r{};
  r.route_id = static_cast<std::uint16_t>(g.in(1, 65535));
  const bool profile = g.in(0, 1) == 1;
  r.flags = profile ? static_cast<std::uint8_t>(zr::kFlagProfile | (g.in(0, 1) == 1 ? zr::kFlagStopAtEnd : 0)) : 0;
  r.kappa_max_1e6_per_m = static_cast<std::uint32_t>(extreme ? zr::kCurvatureRawMax : g.in(1, zr::kCurvatureRawMax));
  r.sigma_max_1e6_per_m2 = static_cast<std::uint32_t>(extreme ? 1 : g.in(1, zr::kCurvatureRawMax));
  r.speed_mm_s = static_cast<std::uint16_t>(extreme ? zr::kSpeedRawMax : g.in(1, zr::kSpeedRawMax));
  if (profile) {
    r.v_start_mm_s = static_cast<std::uint16_t>(extreme ? r.speed_mm_s : g.in(0, r.speed_mm_s));
    r.accel_max_mm_s2 = static_cast<std::uint16_t>(g.in(1, zr::kAccelRawMax));
    r.decel_max_mm_s2 = static_cast<std::uint16_t>(extreme ? zr::kAccelRawMax : g.in(1, zr::kAccelRawMax));
    r.jerk_max_mm_s3 = static_cast<std::uint16_t>(g.in(1, zr::kAccelRawMax));
    r.lat_accel_max_mm_s2 = static_cast<std::uint16_t>(extreme ? 1 : g.in(1, zr::kAccelRawMax));
  }
  r.n_waypoints = n;
  for (std::uint8_t i = 0; i < n; ++i) {
    zr::WaypointRaw& w = r.waypoints[i];
    w.x_mm = static_cast<std::int32_t>(extreme ? (i % 2 == 0 ? zr::kPosRawMin : zr::kPosRawMax)
                                               : g.in(zr::kPosRawMin, zr::kPosRawMax));
    w.y_mm = static_cast<std::int32_t>(g.in(zr::kPosRawMin, zr::kPosRawMax));
    w.heading_1e4_rad = static_cast<std::int16_t>(extreme ? (i % 2 == 0 ? -zr::kHeadingRawMax : zr::kHeadingRawMax)
                                                          : g.in(-zr::kHeadingRawMax, zr::kHeadingRawMax));
    w.speed_cap_mm_s = static_cast<std::uint16_t>(g.in(0, 1) == 1 ? g.in(0, zr::kSpeedRawMax) : 0);
    w.flags = static_cast<std::uint8_t>(g.in(0, 1));
  }
  return r;
}

/// Field-by-field equality of two routes (the first n_waypoints waypoints).
inline bool same_route(const zr::RouteRaw& a, const zr::RouteRaw& b) {
  if (a.route_id != b.route_id || a.flags != b.flags || a.kappa_max_1e6_per_m != b.kappa_max_1e6_per_m ||
      a.sigma_max_1e6_per_m2 != b.sigma_max_1e6_per_m2 || a.speed_mm_s != b.speed_mm_s ||
      a.v_start_mm_s != b.v_start_mm_s || a.accel_max_mm_s2 != b.accel_max_mm_s2 ||
      a.decel_max_mm_s2 != b.decel_max_mm_s2 || a.jerk_max_mm_s3 != b.jerk_max_mm_s3 ||
      a.lat_accel_max_mm_s2 != b.lat_accel_max_mm_s2 || a.n_waypoints != b.n_waypoints) {
    return false;
  }
  for (std::size_t i = 0; i < a.n_waypoints && i < zr::kMaxWaypoints; ++i) {
    const zr::WaypointRaw& u = a.waypoints[i];
    const zr::WaypointRaw& v = b.waypoints[i];
    if (u.x_mm != v.x_mm || u.y_mm != v.y_mm || u.heading_1e4_rad != v.heading_1e4_rad ||
        u.speed_cap_mm_s != v.speed_cap_mm_s || u.flags != v.flags) {
      return false;
    }
  }
  return true;
}

}  // namespace route_samples
