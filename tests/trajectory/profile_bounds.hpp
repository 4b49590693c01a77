// Lower bounds on the duration of a speed profile over a CC path (host test helper, double,
// std math): the jerk-free time-optimal forward-backward profile on a fine arc-length grid
// with the exact kappa(s), and the jerk-limited double-S optimum of the same length on a
// straight line (docs/speed-profile.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "ztrack/planner/segment.hpp"
#include "ztrack/planner/segment_eval.hpp"
#include "ztrack/trajectory/speed_profile.hpp"

namespace ztrack_test {

/// kappa at arc length s of the path (exact, segment by segment; the last segment past the end).
template <std::size_t N>
double path_kappa(const ztrack::planner::CcPath<double, N>& path, double s) {
  double s0 = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double l = path[i].length_m;
    if (s < s0 + l || i + 1 == path.size()) return ztrack::planner::kappa_at(path[i], std::min(std::max(s - s0, 0.0), l));
    s0 += l;
  }
  return 0.0;
}

/// The jerk-free forward-backward profile v(s) on n + 1 grid points and its duration.
struct JerkFreeProfile {
  std::vector<double> s_m, v_m_s, cap_m_s;
  double duration_s{0.0};
};

/// Jerk-free time-optimal v(s) under speed, accel, decel and lateral limits (classic
/// forward-backward pass on a grid of n intervals, exact kappa at every grid point).
template <std::size_t N>
JerkFreeProfile jerk_free_optimum(const ztrack::planner::CcPath<double, N>& path,
                                  const ztrack::trajectory::ProfileLimits<double>& lim, std::size_t n = 40000) {
  JerkFreeProfile p;
  const double L = path.length_m();
  const double ds = L / double(n);
  p.s_m.resize(n + 1);
  p.v_m_s.resize(n + 1);
  p.cap_m_s.resize(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    p.s_m[i] = ds * double(i);
    const double k = std::fabs(path_kappa(path, p.s_m[i]));
    p.cap_m_s[i] = k > 0 ? std::min(lim.speed_m_s, std::sqrt(lim.lat_accel_max_m_s2 / k)) : lim.speed_m_s;
  }
  p.v_m_s[0] = std::min(lim.v_start_m_s, p.cap_m_s[0]);
  for (std::size_t i = 0; i < n; ++i) {
    p.v_m_s[i + 1] = std::min(p.cap_m_s[i + 1], std::sqrt(p.v_m_s[i] * p.v_m_s[i] + 2 * lim.accel_max_m_s2 * ds));
  }
  if (lim.stop_at_end) p.v_m_s[n] = 0.0;
  for (std::size_t i = n; i > 0; --i) {
    p.v_m_s[i - 1] =
        std::min(p.v_m_s[i - 1], std::sqrt(p.v_m_s[i] * p.v_m_s[i] + 2 * lim.decel_max_m_s2 * ds));
  }
  double t = 0.0;
  for (std::size_t i = 0; i < n; ++i) t += 2 * ds / (p.v_m_s[i] + p.v_m_s[i + 1]);
  p.duration_s = t;
  return p;
}

/// Jerk-limited optimum over length L on a straight line from v_start to rest (double-S):
/// the highest peak w <= speed whose two S-curves fit, then cruise at w.
inline double double_s_optimum(double length_m, const ztrack::trajectory::ProfileLimits<double>& lim) {
  using ztrack::trajectory::s_curve;
  auto need = [&](double w) {
    const double up = w > lim.v_start_m_s ? s_curve(lim.v_start_m_s, w, lim.accel_max_m_s2, lim.jerk_max_m_s3).distance_m : 0.0;
    const double dn = lim.stop_at_end ? s_curve(w, 0.0, lim.decel_max_m_s2, lim.jerk_max_m_s3).distance_m : 0.0;
    return up + dn;
  };
  double lo = lim.v_start_m_s, hi = lim.speed_m_s;
  if (need(hi) > length_m) {
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (lo + hi);
      (need(mid) <= length_m ? lo : hi) = mid;
    }
    hi = lo;
  }
  const double w = hi;
  const double t_up = w > lim.v_start_m_s ? s_curve(lim.v_start_m_s, w, lim.accel_max_m_s2, lim.jerk_max_m_s3).duration_s : 0.0;
  const double t_dn = lim.stop_at_end ? s_curve(w, 0.0, lim.decel_max_m_s2, lim.jerk_max_m_s3).duration_s : 0.0;
  return t_up + t_dn + (length_m - need(w)) / w;
}

}  // namespace ztrack_test
