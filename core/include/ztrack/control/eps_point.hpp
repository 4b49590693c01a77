// The eps-point in front of the vehicle and the algebraic map that makes it a free
// double integrator (eq:control_ref_position, eq:eps_matrix_definitions,
// eq:derivative_control_input, eq:a_bar_control_input, lem:converge_unicycle).
#pragma once

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"

namespace ztrack {
namespace control {

/// eps-point q_eps = [x, y] + eps [cos psi, sin psi] (eq:control_ref_position).
template <class S>
Vec2<S> eps_point(S x_m, S y_m, S psi_rad, S eps_m) {
  return Vec2<S>(x_m + eps_m * m::cos(psi_rad), y_m + eps_m * m::sin(psi_rad));
}

/// R_eps = [[cos psi, -eps sin psi], [sin psi, eps cos psi]] (eq:eps_matrix_definitions).
template <class S>
Mat2<S> r_eps(S psi_rad, S eps_m) {
  const S cp = m::cos(psi_rad), sp = m::sin(psi_rad);
  Mat2<S> R;
  R << cp, -eps_m * sp, sp, eps_m * cp;
  return R;
}

/// TRUE inverse R_eps^-1 = [[cos psi, sin psi], [-sin psi / eps, cos psi / eps]]
/// (lem:converge_unicycle). Erratum: the paper prints [[cos, -sin/eps], [sin, cos/eps]],
/// which is not the inverse of R_eps (NOTES.md erratum 1); with it the eps-point does not
/// follow its reference. det R_eps = eps, so eps > 0 is required.
template <class S>
Mat2<S> r_eps_inv(S psi_rad, S eps_m) {
  const S cp = m::cos(psi_rad), sp = m::sin(psi_rad);
  Mat2<S> Ri;
  Ri << cp, sp, -sp / eps_m, cp / eps_m;
  return Ri;
}

/// omega_hat = [[0, -eps omega], [omega / eps, 0]] (eq:eps_matrix_definitions).
template <class S>
Mat2<S> omega_hat(S omega_rad_s, S eps_m) {
  Mat2<S> W;
  W << c<S>(0), -eps_m * omega_rad_s, omega_rad_s / eps_m, c<S>(0);
  return W;
}

/// eps-point velocity qdot_eps = R_eps [v, omega] (eq:derivative_control_input).
template <class S>
Vec2<S> eps_point_velocity(S psi_rad, S v_m_s, S omega_rad_s, S eps_m) {
  return r_eps<S>(psi_rad, eps_m) * Vec2<S>(v_m_s, omega_rad_s);
}

/// eps-point acceleration qdd_eps = R_eps omega_hat [v, omega] + R_eps [a, alpha]
/// (lem:converge_unicycle proof, second line under eq:derivative_control_input).
template <class S>
Vec2<S> eps_point_acceleration(S psi_rad, S v_m_s, S omega_rad_s, S a_m_s2, S alpha_rad_s2,
                               S eps_m) {
  const Mat2<S> R = r_eps<S>(psi_rad, eps_m);
  return R * (omega_hat<S>(omega_rad_s, eps_m) * Vec2<S>(v_m_s, omega_rad_s)) +
         R * Vec2<S>(a_m_s2, alpha_rad_s2);
}

/// Unicycle inputs [a, alpha] = R_eps^-1 u_eps - omega_hat [v, omega] that make
/// qdd_eps = u_eps (eq:a_bar_control_input).
template <class S>
Vec2<S> eps_unicycle_input(S psi_rad, S v_m_s, S omega_rad_s, S eps_m, const Vec2<S>& u_eps_m_s2) {
  return r_eps_inv<S>(psi_rad, eps_m) * u_eps_m_s2 -
         omega_hat<S>(omega_rad_s, eps_m) * Vec2<S>(v_m_s, omega_rad_s);
}

}  // namespace control
}  // namespace ztrack
