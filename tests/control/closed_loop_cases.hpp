// The analytic references and initial conditions shared by the closed-loop tests.
#pragma once

#include <cmath>

#include "closed_loop.hpp"
#include "ztrack/reference/analytic.hpp"

namespace cl {

namespace ref = ztrack::reference;
using ztrack::Vec2;

enum class RefKind { Line, Circle, Cosine, Lemniscate };

inline const char* name(RefKind k) {
  switch (k) {
    case RefKind::Line: return "line";
    case RefKind::Circle: return "circle";
    case RefKind::Cosine: return "cosine";
    case RefKind::Lemniscate: return "lemniscate";
  }
  return "?";
}

/// The four analytic references, in Scalar S: line at 4.1 m/s, circle r = 20 m at 4 m/s,
/// cosine (v_x = 4 m/s, A = 5 m, w = 0.4 rad/s), Gerono lemniscate (a = 25 m, w = 0.15 rad/s,
/// speed 2.48..5.3 m/s).
template <class S>
struct References {
  ref::LineReference<S> line{Vec2<S>(S(0), S(0)), Vec2<S>(S(4), S(1))};
  ref::CircleReference<S> circle{Vec2<S>(S(0), S(0)), S(20), S(0.2), S(0)};
  ref::CosineReference<S> cosine{Vec2<S>(S(0), S(0)), S(4), S(5), S(0.4)};
  ref::LemniscateReference<S> lemniscate{Vec2<S>(S(0), S(0)), S(25), S(0.15)};
};

/// Calls fn(ref_s, ref_d) with the S and double versions of reference k.
template <class S, class Fn>
auto with_reference(RefKind k, Fn fn) {
  static const References<S> rs;
  static const References<double> rd;
  switch (k) {
    case RefKind::Line: return fn(rs.line, rd.line);
    case RefKind::Circle: return fn(rs.circle, rd.circle);
    case RefKind::Cosine: return fn(rs.cosine, rd.cosine);
    case RefKind::Lemniscate: break;
  }
  return fn(rs.lemniscate, rd.lemniscate);
}

/// Start offset from x_r(0) by (dx, dy) metres with heading psi_r(0) + dpsi and speed
/// v_scale * v_r(0) (phi = omega = 0).
template <class RefD>
Initial offset_start(const RefD& r, double dx_m, double dy_m, double dpsi_rad, double v_scale) {
  ztrack::ReferenceDerivatives<double> d;
  r.evaluate(0.0, d);
  const double psi_r = std::atan2(d.v_m_s(1), d.v_m_s(0));
  return Initial{d.p_m(0) + dx_m, d.p_m(1) + dy_m, psi_r + dpsi_rad, v_scale * d.v_m_s.norm(), 0.0,
                 0.0};
}

inline constexpr double deg(double d) { return d * 3.14159265358979323846 / 180.0; }

/// Initial condition used for reference k: several metres off and up to 80 degrees of
/// heading error, alternating sign.
template <class RefD>
Initial standard_start(RefKind k, const RefD& r) {
  switch (k) {
    case RefKind::Line: return offset_start(r, -3.0, 4.0, deg(80), 0.5);
    case RefKind::Circle: return offset_start(r, 4.0, -3.0, deg(-80), 0.5);
    case RefKind::Cosine: return offset_start(r, -2.0, -5.0, deg(60), 0.5);
    case RefKind::Lemniscate: break;
  }
  return offset_start(r, 3.0, 3.0, deg(-70), 0.5);
}

/// Runs tracker type T<S> (ZeroErrorTracker or PlainEpsTracker) on reference k.
template <class S, template <class> class T>
Figures run_case(RefKind k, const Scenario& sc, double eps_m, double k_p, double k_d,
                 const Initial* start = nullptr) {
  T<S> trk;
  const ztrack::Status st = trk.configure(ctl::EpsTrackerParams<S>{S(eps_m), S(k_p), S(k_d), S(0.1)});
  if (st != ztrack::Status::Ok) {
    Figures bad;
    bad.finite = false;
    return bad;
  }
  return with_reference<S>(k, [&](const auto& rs, const auto& rd) {
    const Initial x0 = start ? *start : standard_start(k, rd);
    return run<S>(trk, rs, rd, x0, sc, eps_m);
  });
}

}  // namespace cl
