// Pure pursuit (Coulter 1992), the textbook form on the rear axle: the goal point is
// the first point of the reference path at distance l_d = k * v + l_min ahead of the
// rear axle, and the steering angle is delta = atan(2 L sin(alpha) / l_d), alpha the
// bearing of the goal point in the vehicle frame. A geometric path follower: it does
// not know the clock, the application adds the speed loop.
#pragma once

#include "ztrack/control/reference_projection.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace control {

/// Pure-pursuit gains: look-ahead l_d = k_lookahead_s * v + l_min_m, and the search window.
template <class S>
struct PurePursuitParams {
  S k_lookahead_s{c<S>(0.6)};   ///< look-ahead growth with speed, seconds
  S l_min_m{c<S>(2.0)};         ///< look-ahead at standstill, metres
  S search_back_s{c<S>(1.0)};   ///< nearest-point search starts this long before the hint
  S search_ahead_s{c<S>(3.0)};  ///< and ends this long after it
};

/// Output of a geometric steering law: the steering angle and the points it used.
template <class S>
struct GeometricSteer {
  S steer_rad{};              ///< commanded steering angle, within +-max_steer_rad
  S lookahead_m{};            ///< distance to the goal point actually used (pure pursuit)
  S cross_track_m{};          ///< signed lateral error, left of the vehicle positive (Stanley)
  S heading_error_rad{};      ///< path heading minus vehicle heading (Stanley)
  PathPoint<S> nearest{};     ///< foot point on the path (rear axle for PP, front axle for Stanley)
  PathPoint<S> target{};      ///< goal point (pure pursuit) or the foot point (Stanley)
  bool saturated{false};      ///< steer_rad was limited
  Status status{Status::NotReady};
};

/// Pure-pursuit steering law on the rear axle.
template <class S>
class PurePursuit {
 public:
  /// Validates and stores the gains and the vehicle's wheelbase and steering limit.
  Status configure(const PurePursuitParams<S>& p, S wheelbase_m, S max_steer_rad) {
    if (!m::isfinite(p.k_lookahead_s) || !m::isfinite(p.l_min_m) || !m::isfinite(wheelbase_m) ||
        !m::isfinite(max_steer_rad) || !m::isfinite(p.search_back_s) ||
        !m::isfinite(p.search_ahead_s) || p.k_lookahead_s < S(0) || !(p.l_min_m > S(0)) ||
        !(wheelbase_m > S(0)) || !(max_steer_rad > S(0)) || p.search_back_s < S(0) ||
        !(p.search_ahead_s > S(0))) {
      configured_ = false;
      return Status::InvalidArgument;
    }
    p_ = p;
    wheelbase_m_ = wheelbase_m;
    max_steer_rad_ = max_steer_rad;
    configured_ = true;
    return Status::Ok;
  }

  /// Look-ahead distance l_d = k * v + l_min (pure pursuit), v clipped at 0.
  S lookahead_m(S v_m_s) const { return p_.k_lookahead_s * m::max(v_m_s, S(0)) + p_.l_min_m; }

  /// Steering angle delta = atan(2 L sin(alpha) / l) toward the goal point; t_hint_s is the
  /// previous foot point's time (or the clock at start), t_min_s the reference's start.
  template <class Ref>
  GeometricSteer<S> step(const Ref& ref, S t_hint_s, S t_min_s, const Vec2<S>& rear_m, S psi_rad,
                         S v_m_s) const {
    GeometricSteer<S> out;
    if (!configured_) {
      out.status = Status::NotReady;
      return out;
    }
    if (!m::isfinite(rear_m.x()) || !m::isfinite(rear_m.y()) || !m::isfinite(psi_rad) ||
        !m::isfinite(v_m_s) || !m::isfinite(t_hint_s)) {
      out.status = Status::NotFinite;
      return out;
    }
    const S lo = m::max(t_min_s, t_hint_s - p_.search_back_s);
    const Status sn = nearest_on_reference(ref, rear_m, lo, t_hint_s + p_.search_ahead_s, out.nearest);
    if (sn != Status::Ok) {
      out.status = sn;
      return out;
    }
    // Off the path by d, the goal is taken at sqrt(d^2 + l_d^2): l_d on the path, and a
    // goal ahead of the foot point always exists.
    const S l_d = lookahead_m(v_m_s);
    const S l = m::hypot(out.nearest.dist_m, l_d);
    const S dt = l / (m::max(out.nearest.v_m_s, c<S>(0.1)) * S(16));
    const Status sg = point_at_distance_ahead(ref, rear_m, out.nearest.t_s, l, dt, out.target);
    if (sg != Status::Ok) {
      out.status = sg;
      return out;
    }
    const Vec2<S> d = out.target.p_m - rear_m;
    const S alpha = m::wrap_pi(m::atan2(d.y(), d.x()) - psi_rad);
    out.lookahead_m = d.norm();
    if (!(out.lookahead_m > m::epsilon<S>())) {
      out.status = Status::InvalidArgument;
      return out;
    }
    const S delta = m::atan(S(2) * wheelbase_m_ * m::sin(alpha) / out.lookahead_m);
    out.steer_rad = m::clamp(delta, -max_steer_rad_, max_steer_rad_);
    out.saturated = out.steer_rad != delta;
    out.status = Status::Ok;
    return out;
  }

 private:
  PurePursuitParams<S> p_{};
  S wheelbase_m_{c<S>(2.5)};
  S max_steer_rad_{c<S>(0.6)};
  bool configured_{false};
};

}  // namespace control
}  // namespace ztrack
