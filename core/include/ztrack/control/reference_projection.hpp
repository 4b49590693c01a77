// Geometry of a time-indexed reference seen as a path: the point of x_r(.) nearest
// to a given point, and the first point ahead at a given distance. Used by the
// geometric trackers (pure pursuit, Stanley), which follow the path, not the clock.
//
// Both searches are bounded: a fixed number of samples over a caller-given time
// window, then a fixed number of refinement iterations. No allocation, no loops
// whose length depends on the data.
#pragma once

#include <cstddef>

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/reference/reference.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace control {

/// A point of the reference path: its time parameter, position, unit tangent and speed.
template <class S>
struct PathPoint {
  S t_s{};                                  ///< time parameter of the point on x_r(.)
  Vec2<S> p_m{Vec2<S>::Zero()};             ///< x_r(t_s)
  Vec2<S> tangent{Vec2<S>(S(1), S(0))};     ///< unit vector along dx_r/dt
  S psi_rad{};                              ///< path heading atan2(dy_r, dx_r) (eq:heading)
  S v_m_s{};                                ///< reference speed |dx_r/dt| (eq:app:velocity)
  S a_m_s2{};                               ///< tangential reference acceleration (eq:reference_trajectory_flat_states a_r)
  S dist_m{};                               ///< distance from the query point to p_m
  Status status{Status::NotReady};
};

/// Evaluates x_r at t_s and fills a PathPoint relative to `query` (eq:reference_trajectory_flat_states, psi_r, v_r, a_r).
template <class S, class Ref>
Status path_point_at(const Ref& ref, S t_s, const Vec2<S>& query, PathPoint<S>& out) {
  out = PathPoint<S>{};
  ReferenceDerivatives<S> d;
  const Status st = ref.evaluate(t_s, d);
  out.t_s = t_s;
  out.status = st;
  if (st != Status::Ok) return st;
  const S v = m::hypot(d.v_m_s.x(), d.v_m_s.y());
  if (!m::isfinite(v) || !m::isfinite(d.p_m.x()) || !m::isfinite(d.p_m.y())) {
    out.status = Status::NotFinite;
    return out.status;
  }
  out.p_m = d.p_m;
  out.v_m_s = v;
  if (d.has_path) {
    // A path reference gives its tangent also at rest (docs/speed-profile.md).
    out.tangent = Vec2<S>(m::cos(d.psi_rad), m::sin(d.psi_rad));
    out.psi_rad = d.psi_rad;
    out.a_m_s2 = d.accel_m_s2;
  } else if (v > m::epsilon<S>()) {
    out.tangent = d.v_m_s / v;
    out.psi_rad = m::atan2(d.v_m_s.y(), d.v_m_s.x());
    out.a_m_s2 = out.tangent.dot(d.a_m_s2);
  } else {
    out.status = Status::ReferenceSpeedTooLow;
  }
  out.dist_m = (d.p_m - query).norm();
  return out.status;
}

/// Number of samples and refinement iterations of the bounded searches below.
constexpr std::size_t kProjectionSamples = 48;
constexpr std::size_t kProjectionRefinements = 24;

/// True if the nearest-point search may use a point of this status: x_r was evaluated
/// (Ok, or ReferenceSpeedTooLow where only the tangent is undefined).
constexpr bool searchable(Status s) { return s == Status::Ok || s == Status::ReferenceSpeedTooLow; }

/// True if a is a searchable point nearer to the query than b, or searchable when b is not.
template <class S>
bool nearer(const PathPoint<S>& a, const PathPoint<S>& b) {
  if (searchable(a.status) != searchable(b.status)) return searchable(a.status);
  return a.dist_m < b.dist_m;
}

/// Point of x_r(t), t in [t_lo_s, t_hi_s], nearest to `query` (the foot point of the
/// geometric trackers' cross-track error): sampled minimum, then golden-section refinement.
template <class S, class Ref>
Status nearest_on_reference(const Ref& ref, const Vec2<S>& query, S t_lo_s, S t_hi_s,
                            PathPoint<S>& out) {
  if (!m::isfinite(query.x()) || !m::isfinite(query.y()) || !m::isfinite(t_lo_s) ||
      !m::isfinite(t_hi_s)) {
    out.status = Status::NotFinite;
    return out.status;
  }
  if (!(t_lo_s < t_hi_s)) {
    out.status = Status::InvalidArgument;
    return out.status;
  }
  const S h = (t_hi_s - t_lo_s) / S(kProjectionSamples - 1);
  S best_t = t_lo_s;
  S best_d = ScalarTraits<S>::max();
  bool any = false;
  for (std::size_t i = 0; i < kProjectionSamples; ++i) {
    const S t = t_lo_s + h * S(i);
    PathPoint<S> pp;
    if (!searchable(path_point_at(ref, t, query, pp))) continue;
    if (pp.dist_m < best_d) {
      best_d = pp.dist_m;
      best_t = t;
      any = true;
    }
  }
  if (!any) {
    out.status = Status::OutOfRange;
    return out.status;
  }
  // Golden-section search on [best_t - h, best_t + h] clipped to the window.
  S a = m::max(t_lo_s, best_t - h);
  S b = m::min(t_hi_s, best_t + h);
  const S g = c<S>(0.6180339887498949);
  S x1 = b - g * (b - a);
  S x2 = a + g * (b - a);
  PathPoint<S> p1, p2;
  path_point_at(ref, x1, query, p1);
  path_point_at(ref, x2, query, p2);
  for (std::size_t k = 0; k < kProjectionRefinements; ++k) {
    if (nearer(p1, p2)) {
      b = x2;
      x2 = x1;
      p2 = p1;
      x1 = b - g * (b - a);
      path_point_at(ref, x1, query, p1);
    } else {
      a = x1;
      x1 = x2;
      p1 = p2;
      x2 = a + g * (b - a);
      path_point_at(ref, x2, query, p2);
    }
  }
  out = nearer(p1, p2) ? p1 : p2;
  if (!searchable(out.status) || out.dist_m > best_d) path_point_at(ref, best_t, query, out);
  return out.status;
}

/// First point of x_r(t), t >= t_from_s, at distance >= l_m from `query` (the pure-pursuit
/// goal point): marches ahead in steps of dt_s, then bisects the crossing.
template <class S, class Ref>
Status point_at_distance_ahead(const Ref& ref, const Vec2<S>& query, S t_from_s, S l_m, S dt_s,
                               PathPoint<S>& out) {
  if (!m::isfinite(l_m) || !m::isfinite(dt_s) || !(l_m > S(0)) || !(dt_s > S(0))) {
    out.status = Status::InvalidArgument;
    return out.status;
  }
  PathPoint<S> prev;
  if (path_point_at(ref, t_from_s, query, prev) != Status::Ok) {
    out = prev;
    return out.status;
  }
  if (prev.dist_m >= l_m) {
    out = prev;
    return out.status;
  }
  constexpr std::size_t kMarch = 256;
  for (std::size_t i = 1; i <= kMarch; ++i) {
    const S t = t_from_s + dt_s * S(i);
    PathPoint<S> cur;
    if (path_point_at(ref, t, query, cur) != Status::Ok) {
      out = prev;
      return cur.status;
    }
    if (cur.dist_m >= l_m) {
      S lo = prev.t_s, hi = cur.t_s;
      for (std::size_t k = 0; k < kProjectionRefinements; ++k) {
        const S mid = c<S>(0.5) * (lo + hi);
        PathPoint<S> pm;
        path_point_at(ref, mid, query, pm);
        if (pm.dist_m >= l_m) hi = mid; else lo = mid;
      }
      return path_point_at(ref, hi, query, out);
    }
    prev = cur;
  }
  out = prev;
  out.status = Status::OutOfRange;
  return out.status;
}

/// True if a geometric tracker's wheelbase and steering limit are finite and > 0 and its
/// nearest-point search window (search_back_s >= 0, search_ahead_s > 0) is finite.
template <class S>
bool valid_steer_geometry(S wheelbase_m, S max_steer_rad, S search_back_s, S search_ahead_s) {
  return m::isfinite(wheelbase_m) && m::isfinite(max_steer_rad) && m::isfinite(search_back_s) &&
         m::isfinite(search_ahead_s) && wheelbase_m > S(0) && max_steer_rad > S(0) && search_back_s >= S(0) &&
         search_ahead_s > S(0);
}

/// The geometric trackers' common first step: NotFinite unless the rear-axle pose, speed and
/// hint are finite (out untouched), else the foot point of `query` on x_r(t) for t in
/// [max(t_min_s, t_hint_s - search_back_s), t_hint_s + search_ahead_s] (nearest_on_reference).
template <class S, class Ref>
Status foot_point_near_hint(const Ref& ref, const Vec2<S>& query, const Vec2<S>& rear_m, S psi_rad, S v_m_s,
                            S t_hint_s, S t_min_s, S search_back_s, S search_ahead_s, PathPoint<S>& out) {
  if (!m::isfinite(rear_m.x()) || !m::isfinite(rear_m.y()) || !m::isfinite(psi_rad) || !m::isfinite(v_m_s) ||
      !m::isfinite(t_hint_s)) {
    return Status::NotFinite;
  }
  const S lo = m::max(t_min_s, t_hint_s - search_back_s);
  return nearest_on_reference(ref, query, lo, t_hint_s + search_ahead_s, out);
}

}  // namespace control
}  // namespace ztrack
