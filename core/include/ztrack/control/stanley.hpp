// Stanley steering (Thrun et al. 2006, Hoffmann et al. 2007), the textbook form on
// the front axle: delta = psi_e + atan(k e / (k_soft + v)), psi_e the path heading at
// the point nearest to the front axle minus the vehicle heading, e the signed
// cross-track error of the front axle (path to the left positive). A geometric path
// follower: it does not know the clock, the application adds the speed loop.
#pragma once

#include "ztrack/control/pure_pursuit.hpp"
#include "ztrack/control/reference_projection.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace control {

/// Stanley gains and the nearest-point search window.
template <class S>
struct StanleyParams {
  S k_gain{c<S>(1.0)};          ///< cross-track gain k, 1/s
  S k_soft_m_s{c<S>(1.0)};      ///< softening speed k_soft, m/s (keeps the law finite at v = 0)
  S search_back_s{c<S>(1.0)};   ///< nearest-point search starts this long before the hint
  S search_ahead_s{c<S>(3.0)};  ///< and ends this long after it
};

/// Stanley steering law on the front axle.
template <class S>
class Stanley : public detail::GeometricSteerLaw<S, StanleyParams<S>> {
 public:
  /// Validates and stores the gains and the vehicle's wheelbase and steering limit.
  Status configure(const StanleyParams<S>& p, S wheelbase_m, S max_steer_rad) {
    return this->store(m::isfinite(p.k_gain) && m::isfinite(p.k_soft_m_s) && p.k_gain > S(0) && p.k_soft_m_s > S(0),
                       p, wheelbase_m, max_steer_rad);
  }

  /// Front-axle position x + L [cos psi, sin psi] (Stanley's control point).
  Vec2<S> front_axle_m(const Vec2<S>& rear_m, S psi_rad) const {
    return rear_m + this->wheelbase_m_ * Vec2<S>(m::cos(psi_rad), m::sin(psi_rad));
  }

  /// Steering angle delta = psi_e + atan(k e / (k_soft + v)), clipped to +-max_steer;
  /// t_hint_s is the previous foot point's time (or the clock at start).
  template <class Ref>
  GeometricSteer<S> step(const Ref& ref, S t_hint_s, S t_min_s, const Vec2<S>& rear_m, S psi_rad,
                         S v_m_s) const {
    GeometricSteer<S> out;
    const Vec2<S> front = front_axle_m(rear_m, psi_rad);
    out.status = this->foot_point(ref, front, rear_m, psi_rad, v_m_s, t_hint_s, t_min_s, out.nearest);
    if (out.status != Status::Ok) return out;
    out.target = out.nearest;
    const Vec2<S> n(-out.nearest.tangent.y(), out.nearest.tangent.x());
    out.cross_track_m = n.dot(out.nearest.p_m - front);
    out.heading_error_rad = m::wrap_pi(out.nearest.psi_rad - psi_rad);
    const StanleyParams<S>& p = this->p_;
    return this->finish(out, out.heading_error_rad +
                                 m::atan(p.k_gain * out.cross_track_m / (p.k_soft_m_s + m::max(v_m_s, S(0)))));
  }
};

}  // namespace control
}  // namespace ztrack
