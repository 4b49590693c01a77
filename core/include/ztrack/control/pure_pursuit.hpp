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

namespace detail {

/// What the geometric steering laws share: gains P (with search_back_s, search_ahead_s), the
/// vehicle's wheelbase and steering limit, the foot-point search and the steering clip.
template <class S, class P>
class GeometricSteerLaw {
 protected:
  /// Stores the parameters if gains_ok and valid_steer_geometry; otherwise InvalidArgument, unconfigured.
  Status store(bool gains_ok, const P& p, S wheelbase_m, S max_steer_rad) {
    if (!gains_ok || !valid_steer_geometry(wheelbase_m, max_steer_rad, p.search_back_s, p.search_ahead_s)) {
      configured_ = false;
      return Status::InvalidArgument;
    }
    p_ = p;
    wheelbase_m_ = wheelbase_m;
    max_steer_rad_ = max_steer_rad;
    configured_ = true;
    return Status::Ok;
  }

  /// NotReady unless configured, else the foot point of query near t_hint_s (foot_point_near_hint).
  template <class Ref>
  Status foot_point(const Ref& ref, const Vec2<S>& query, const Vec2<S>& rear_m, S psi_rad, S v_m_s, S t_hint_s,
                    S t_min_s, PathPoint<S>& out) const {
    if (!configured_) return Status::NotReady;
    return foot_point_near_hint(ref, query, rear_m, psi_rad, v_m_s, t_hint_s, t_min_s, p_.search_back_s,
                                p_.search_ahead_s, out);
  }

  /// out with steer_rad = delta clipped to +-max_steer_rad, the saturation flag and status Ok.
  GeometricSteer<S> finish(GeometricSteer<S>& out, S delta_rad) const {
    out.steer_rad = m::clamp(delta_rad, -max_steer_rad_, max_steer_rad_);
    out.saturated = out.steer_rad != delta_rad;
    out.status = Status::Ok;
    return out;
  }

  P p_{};
  S wheelbase_m_{c<S>(2.5)};
  S max_steer_rad_{c<S>(0.6)};
  bool configured_{false};
};

}  // namespace detail

/// Pure-pursuit steering law on the rear axle.
template <class S>
class PurePursuit : public detail::GeometricSteerLaw<S, PurePursuitParams<S>> {
 public:
  /// Validates and stores the gains and the vehicle's wheelbase and steering limit.
  Status configure(const PurePursuitParams<S>& p, S wheelbase_m, S max_steer_rad) {
    return this->store(m::isfinite(p.k_lookahead_s) && m::isfinite(p.l_min_m) && p.k_lookahead_s >= S(0) &&
                           p.l_min_m > S(0),
                       p, wheelbase_m, max_steer_rad);
  }

  /// Look-ahead distance l_d = k * v + l_min (pure pursuit), v clipped at 0.
  S lookahead_m(S v_m_s) const { return this->p_.k_lookahead_s * m::max(v_m_s, S(0)) + this->p_.l_min_m; }

  /// Steering angle delta = atan(2 L sin(alpha) / l) toward the goal point; t_hint_s is the
  /// previous foot point's time (or the clock at start), t_min_s the reference's start.
  template <class Ref>
  GeometricSteer<S> step(const Ref& ref, S t_hint_s, S t_min_s, const Vec2<S>& rear_m, S psi_rad,
                         S v_m_s) const {
    GeometricSteer<S> out;
    out.status = this->foot_point(ref, rear_m, rear_m, psi_rad, v_m_s, t_hint_s, t_min_s, out.nearest);
    if (out.status != Status::Ok) return out;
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
    return this->finish(out, m::atan(S(2) * this->wheelbase_m_ * m::sin(alpha) / out.lookahead_m));
  }
};

}  // namespace control
}  // namespace ztrack
