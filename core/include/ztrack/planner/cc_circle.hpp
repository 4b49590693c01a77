// The CC circle of Fraichard & Scheuer (2004) for limits (kappa_max, sigma_max).
//
// Canonical left turn from the origin, heading 0, curvature 0: a clothoid of sharpness sigma_max
// reaches kappa_max after L = kappa/sigma metres at heading theta_i = kappa^2 / (2 sigma) and point
//   x_i = sqrt(pi/sigma) C(kappa / sqrt(pi sigma)),  y_i = sqrt(pi/sigma) S(kappa / sqrt(pi sigma))
// (eq:fresnel_integrals). The arc of radius 1/kappa continuing it has centre
//   Omega = (x_i - sin(theta_i)/kappa, y_i + cos(theta_i)/kappa);
// the CC circle is the circle around Omega through the start: r = |Omega|, and mu = atan(x_c / y_c)
// is the angle between the start heading and the circle's tangent there. Every CC turn starts on
// this circle heading mu inwards from the tangent and ends on it heading mu outwards.
#pragma once

#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/planner/fresnel.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace planner {

/// CC circle parameters for one (kappa_max, sigma_max) pair; all lengths in metres.
template <class S>
struct CcCircle {
  S kappa_max_per_m{};     ///< maximum curvature
  S sigma_max_per_m2{};    ///< maximum sharpness dkappa/ds
  S r_m{};                 ///< CC circle radius
  S mu_rad{};              ///< angle between turn start heading and the circle tangent
  S sin_mu{};              ///< sin(mu)
  S cos_mu{};              ///< cos(mu)
  S clothoid_length_m{};   ///< kappa_max / sigma_max
  S delta_min_rad{};       ///< kappa_max^2 / sigma_max: smallest deflection of a turn reaching kappa_max
  Pose2<S> clothoid_end{}; ///< (x_i, y_i, theta_i) of the canonical 0 -> kappa_max clothoid
  S centre_x_m{};          ///< Omega x in the canonical start frame
  S centre_y_m{};          ///< Omega y in the canonical start frame
};

/// CC circle (r, mu, clothoid end, delta_min) from the limits (eq:fresnel_integrals); kappa or
/// sigma <= 0 or not finite, or a degenerate circle (mu outside (0, pi/2)) -> InvalidArgument and
/// `out` reset to zeros.
template <class S>
Status make_cc_circle(S kappa_max_per_m, S sigma_max_per_m2, CcCircle<S>& out) {
  out = CcCircle<S>{};
  const S k = kappa_max_per_m;
  const S sg = sigma_max_per_m2;
  if (!m::isfinite(k) || !m::isfinite(sg) || !(k > S(0)) || !(sg > S(0))) {
    return Status::InvalidArgument;
  }
  const S scale = m::sqrt(m::pi<S>() / sg);
  S fc;
  S fs;
  fresnel(k / m::sqrt(m::pi<S>() * sg), fc, fs);
  const S xi = scale * fc;
  const S yi = scale * fs;
  const S th = k * k / (c<S>(2) * sg);
  const S xc = xi - m::sin(th) / k;
  const S yc = yi + m::cos(th) / k;
  const S r = m::hypot(xc, yc);
  const S mu = m::atan2(xc, yc);
  if (!m::isfinite(r) || !(r > S(0)) || !(mu > S(0)) || !(mu < m::pi<S>() * c<S>(0.5))) {
    return Status::InvalidArgument;
  }
  CcCircle<S> cc;
  cc.kappa_max_per_m = k;
  cc.sigma_max_per_m2 = sg;
  cc.r_m = r;
  cc.mu_rad = mu;
  cc.sin_mu = xc / r;
  cc.cos_mu = yc / r;
  cc.clothoid_length_m = k / sg;
  cc.delta_min_rad = k * k / sg;
  cc.clothoid_end = Pose2<S>{xi, yi, th};
  cc.centre_x_m = xc;
  cc.centre_y_m = yc;
  out = cc;
  return Status::Ok;
}

}  // namespace planner
}  // namespace ztrack
