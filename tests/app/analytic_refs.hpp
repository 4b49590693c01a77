// Analytic references for the app tests: a straight line and a circle at constant speed.
#pragma once

#include "ztrack/math/scalar.hpp"
#include "ztrack/reference/reference.hpp"
#include "ztrack/status.hpp"

namespace zt_test {

/// x_r(t) = p0 + v t [cos h, sin h].
template <class S>
struct LineRef {
  S x0{}, y0{}, heading{}, v{S(5)};
  ztrack::Status evaluate(S t, ztrack::ReferenceDerivatives<S>& d) const {
    if (!ztrack::m::isfinite(t)) return ztrack::Status::NotFinite;
    const S c = ztrack::m::cos(heading), s = ztrack::m::sin(heading);
    d.p_m = ztrack::Vec2<S>(x0 + v * t * c, y0 + v * t * s);
    d.v_m_s = ztrack::Vec2<S>(v * c, v * s);
    d.a_m_s2.setZero();
    d.j_m_s3.setZero();
    return ztrack::Status::Ok;
  }
};

/// Counter-clockwise circle of radius r about the origin at speed v, starting at (r, 0).
template <class S>
struct CircleRef {
  S r{S(10)}, v{S(5)};
  ztrack::Status evaluate(S t, ztrack::ReferenceDerivatives<S>& d) const {
    if (!ztrack::m::isfinite(t)) return ztrack::Status::NotFinite;
    const S w = v / r;
    const S c = ztrack::m::cos(w * t), s = ztrack::m::sin(w * t);
    d.p_m = ztrack::Vec2<S>(r * c, r * s);
    d.v_m_s = ztrack::Vec2<S>(-r * w * s, r * w * c);
    d.a_m_s2 = ztrack::Vec2<S>(-r * w * w * c, -r * w * w * s);
    d.j_m_s3 = ztrack::Vec2<S>(r * w * w * w * s, -r * w * w * w * c);
    return ztrack::Status::Ok;
  }
};

}  // namespace zt_test
