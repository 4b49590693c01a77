// The eps-trajectory: the point eps ahead of the reference, with its derivatives and
// its own heading, speed and turn rate (eq:eps-trajectory, eq:reference_trajectory,
// eq:y_eps_r_heading_vel_omega_r).
#pragma once

#include "ztrack/control/eps_point.hpp"
#include "ztrack/control/flat_states.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/reference/reference.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace control {

/// q_eps_r and its first two time derivatives plus psi_eps_r, v_eps_r, omega_eps_r.
template <class S>
struct EpsTrajectoryPoint {
  Vec2<S> q_m{Vec2<S>::Zero()};       ///< q_eps_r (eq:eps-trajectory)
  Vec2<S> qd_m_s{Vec2<S>::Zero()};    ///< dq_eps_r/dt (eq:reference_trajectory)
  Vec2<S> qdd_m_s2{Vec2<S>::Zero()};  ///< d2q_eps_r/dt2 (eq:reference_trajectory)
  S psi_eps_r_rad{};                  ///< eq:y_eps_r_heading_vel_omega_r
  S v_eps_r_m_s{};                    ///< eq:y_eps_r_heading_vel_omega_r
  S omega_eps_r_rad_s{};              ///< eq:y_eps_r_heading_vel_omega_r
};

/// eps-trajectory from x_r and its flat states: q_eps_r = x_r + eps [cos psi_r, sin psi_r]
/// (eq:eps-trajectory), qd = R_eps_r v_r, qdd = R_eps_r omega_hat_r v_r + R_eps_r a_r
/// (eq:reference_trajectory), and psi/v/omega of eq:y_eps_r_heading_vel_omega_r.
/// eps <= 0 -> InvalidArgument, v_eps_r == 0 -> ReferenceSpeedTooLow (out zeroed on error),
/// except for flat states from a path (f.from_path): at v_r = 0, q_eps_r rests and its
/// heading is the limit direction of qd = v (T + eps kappa N), psi_r + atan(eps kappa).
template <class S>
Status eps_trajectory(const Vec2<S>& x_r_m, const FlatStates<S>& f, S eps_m,
                      EpsTrajectoryPoint<S>& out) {
  out = EpsTrajectoryPoint<S>{};
  if (!m::isfinite(eps_m) || !(eps_m > c<S>(0))) return Status::InvalidArgument;
  EpsTrajectoryPoint<S> e;
  const Heading<S> h = Heading<S>::of(f.psi_r_rad);  // one sincos for q_eps_r and R_eps_r
  e.q_m = eps_point<S>(x_r_m(0), x_r_m(1), h, eps_m);
  const Mat2<S> R = r_eps<S>(h, eps_m);
  const Vec2<S> v_r(f.v_r_m_s, f.omega_r_rad_s);
  e.qd_m_s = R * v_r;
  e.qdd_m_s2 = R * (omega_hat<S>(f.omega_r_rad_s, eps_m) * v_r) +
               R * Vec2<S>(f.a_r_m_s2, f.alpha_r_rad_s2);
  const S xd = e.qd_m_s(0), yd = e.qd_m_s(1);
  e.v_eps_r_m_s = m::hypot(xd, yd);
  if (!(e.v_eps_r_m_s > c<S>(0)) && f.from_path) {
    e.psi_eps_r_rad = m::wrap_pi<S>(f.psi_r_rad + m::atan(eps_m * f.kappa_r_per_m));
    out = e;
    return Status::Ok;
  }
  if (!(e.v_eps_r_m_s > c<S>(0))) return Status::ReferenceSpeedTooLow;
  e.psi_eps_r_rad = m::atan2(yd, xd);
  e.omega_eps_r_rad_s =
      (xd * e.qdd_m_s2(1) - yd * e.qdd_m_s2(0)) / (e.v_eps_r_m_s * e.v_eps_r_m_s);
  out = e;
  return Status::Ok;
}

/// eps-trajectory straight from the reference derivatives: flat_states then eps_trajectory
/// (eq:reference_trajectory_flat_states, eq:eps-trajectory, eq:reference_trajectory).
template <class S>
Status eps_trajectory(const ReferenceDerivatives<S>& d, S eps_m, S v_min_ref_m_s,
                      FlatStates<S>& flat, EpsTrajectoryPoint<S>& out) {
  out = EpsTrajectoryPoint<S>{};
  const Status st = flat_states<S>(d, v_min_ref_m_s, flat);
  if (st != Status::Ok) return st;
  return eps_trajectory<S>(d.p_m, flat, eps_m, out);
}

}  // namespace control
}  // namespace ztrack
