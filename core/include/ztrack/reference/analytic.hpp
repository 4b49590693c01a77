// Closed-form references x_r(t) with exact derivatives up to the third (the Reference
// interface of reference.hpp; the third derivative feeds alpha_r of
// eq:reference_trajectory_flat_states). Used by tests and scenarios.
#pragma once

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/reference/reference.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace reference {

/// Straight line at constant velocity: x_r(t) = p0 + v t.
template <class S>
class LineReference {
 public:
  /// Line through p0 at t = 0 with constant velocity v.
  LineReference(const Vec2<S>& p0_m, const Vec2<S>& v_m_s) : p0_m_(p0_m), v_m_s_(v_m_s) {}

  /// x_r(t) = p0 + v t and its derivatives (v, 0, 0); NotFinite for a non-finite t or parameter.
  Status evaluate(S t_s, ReferenceDerivatives<S>& out) const {
    out = ReferenceDerivatives<S>{};
    if (!m::isfinite(t_s) || !p0_m_.allFinite() || !v_m_s_.allFinite()) return Status::NotFinite;
    out.p_m = p0_m_ + v_m_s_ * t_s;
    out.v_m_s = v_m_s_;
    return Status::Ok;
  }

 private:
  Vec2<S> p0_m_;
  Vec2<S> v_m_s_;
};

/// Circle at constant angular rate: x_r(t) = c + r [cos th, sin th], th = th0 + w t
/// (w > 0 counter-clockwise, speed r |w|).
template <class S>
class CircleReference {
 public:
  /// Circle of centre c and radius r, angular rate w (rad/s), angle th0 at t = 0.
  CircleReference(const Vec2<S>& centre_m, S radius_m, S omega_rad_s, S phase_rad)
      : centre_m_(centre_m), radius_m_(radius_m), omega_rad_s_(omega_rad_s), phase_rad_(phase_rad) {}

  /// Position on the circle and its first three time derivatives.
  Status evaluate(S t_s, ReferenceDerivatives<S>& out) const {
    out = ReferenceDerivatives<S>{};
    if (!m::isfinite(t_s) || !centre_m_.allFinite() || !m::isfinite(radius_m_) ||
        !m::isfinite(omega_rad_s_) || !m::isfinite(phase_rad_)) {
      return Status::NotFinite;
    }
    const S th = phase_rad_ + omega_rad_s_ * t_s;
    const S ct = m::cos(th), st = m::sin(th);
    const S r = radius_m_, w = omega_rad_s_;
    out.p_m = centre_m_ + Vec2<S>(r * ct, r * st);
    out.v_m_s = Vec2<S>(-r * w * st, r * w * ct);
    out.a_m_s2 = Vec2<S>(-r * w * w * ct, -r * w * w * st);
    out.j_m_s3 = Vec2<S>(r * w * w * w * st, -r * w * w * w * ct);
    return Status::Ok;
  }

 private:
  Vec2<S> centre_m_;
  S radius_m_;
  S omega_rad_s_;
  S phase_rad_;
};

/// Cosine trajectory: x_r(t) = x0 + v_x t, y_r(t) = y0 + A cos(w t).
template <class S>
class CosineReference {
 public:
  /// Cosine from origin with forward speed v_x, amplitude A and angular frequency w.
  CosineReference(const Vec2<S>& origin_m, S v_x_m_s, S amplitude_m, S omega_rad_s)
      : origin_m_(origin_m), v_x_m_s_(v_x_m_s), amplitude_m_(amplitude_m), omega_rad_s_(omega_rad_s) {}

  /// Position on the cosine and its first three time derivatives.
  Status evaluate(S t_s, ReferenceDerivatives<S>& out) const {
    out = ReferenceDerivatives<S>{};
    if (!m::isfinite(t_s) || !origin_m_.allFinite() || !m::isfinite(v_x_m_s_) ||
        !m::isfinite(amplitude_m_) || !m::isfinite(omega_rad_s_)) {
      return Status::NotFinite;
    }
    const S A = amplitude_m_, w = omega_rad_s_;
    const S ct = m::cos(w * t_s), st = m::sin(w * t_s);
    out.p_m = origin_m_ + Vec2<S>(v_x_m_s_ * t_s, A * ct);
    out.v_m_s = Vec2<S>(v_x_m_s_, -A * w * st);
    out.a_m_s2 = Vec2<S>(c<S>(0), -A * w * w * ct);
    out.j_m_s3 = Vec2<S>(c<S>(0), A * w * w * w * st);
    return Status::Ok;
  }

 private:
  Vec2<S> origin_m_;
  S v_x_m_s_;
  S amplitude_m_;
  S omega_rad_s_;
};

/// Lemniscate of Gerono (figure eight): x_r = cx + a sin(w t), y_r = cy + (a/2) sin(2 w t).
/// Its speed a |w| sqrt(cos^2 wt + cos^2 2wt) never vanishes: it is at least (sqrt 7 / 4) a |w|
/// (where cos^2 wt = 3/8) and at most sqrt 2 a |w| (at the crossing).
template <class S>
class LemniscateReference {
 public:
  /// Figure eight of half-width a about centre, angular rate w.
  LemniscateReference(const Vec2<S>& centre_m, S half_width_m, S omega_rad_s)
      : centre_m_(centre_m), a_m_(half_width_m), omega_rad_s_(omega_rad_s) {}

  /// Position on the figure eight and its first three time derivatives.
  Status evaluate(S t_s, ReferenceDerivatives<S>& out) const {
    out = ReferenceDerivatives<S>{};
    if (!m::isfinite(t_s) || !centre_m_.allFinite() || !m::isfinite(a_m_) ||
        !m::isfinite(omega_rad_s_)) {
      return Status::NotFinite;
    }
    const S a = a_m_, w = omega_rad_s_;
    const S th = w * t_s;
    const S c1 = m::cos(th), s1 = m::sin(th);
    const S c2 = m::cos(c<S>(2) * th), s2 = m::sin(c<S>(2) * th);
    out.p_m = centre_m_ + Vec2<S>(a * s1, c<S>(0.5) * a * s2);
    out.v_m_s = Vec2<S>(a * w * c1, a * w * c2);
    out.a_m_s2 = Vec2<S>(-a * w * w * s1, -c<S>(2) * a * w * w * s2);
    out.j_m_s3 = Vec2<S>(-a * w * w * w * c1, -c<S>(4) * a * w * w * w * c2);
    return Status::Ok;
  }

 private:
  Vec2<S> centre_m_;
  S a_m_;
  S omega_rad_s_;
};

/// Reference Ref driven backwards: the same x_r(t) and derivatives, direction -1 (the vehicle's
/// heading points against dx_r/dt; docs/controller.md, "Reverse").
template <class Ref>
class ReverseReference {
 public:
  /// Wraps a copy of the forward reference.
  explicit ReverseReference(const Ref& forward) : ref_(forward) {}

  /// The wrapped reference's x_r(t) and derivatives with direction = -1; its Status.
  template <class S>
  Status evaluate(S t_s, ReferenceDerivatives<S>& out) const {
    const Status st = ref_.evaluate(t_s, out);
    out.direction = -1;
    return st;
  }

 private:
  Ref ref_;
};

/// A line driven backwards at constant velocity (x_r(t) = p0 + v t, heading against v).
template <class S>
using ReverseLineReference = ReverseReference<LineReference<S>>;

/// A circle driven backwards at constant angular rate (heading against dx_r/dt).
template <class S>
using ReverseCircleReference = ReverseReference<CircleReference<S>>;

/// A fixed point x_r(t) = p (v_r = 0): every tracker needing flat states must refuse it
/// (NOTES erratum 7).
template <class S>
class StationaryReference {
 public:
  /// The fixed point p.
  explicit StationaryReference(const Vec2<S>& p_m) : p_m_(p_m) {}

  /// x_r(t) = p, all derivatives zero.
  Status evaluate(S t_s, ReferenceDerivatives<S>& out) const {
    out = ReferenceDerivatives<S>{};
    if (!m::isfinite(t_s) || !p_m_.allFinite()) return Status::NotFinite;
    out.p_m = p_m_;
    return Status::Ok;
  }

 private:
  Vec2<S> p_m_;
};

}  // namespace reference
}  // namespace ztrack
