// The eps-point in front of the vehicle and the algebraic map that makes it a free
// double integrator (eq:control_ref_position, eq:eps_matrix_definitions,
// eq:derivative_control_input, eq:a_bar_control_input, lem:converge_unicycle).
#pragma once

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"

namespace ztrack {
namespace control {

/// cos psi and sin psi of a heading, taken once (m::sincos) by the callers that need both several times.
template <class S>
struct Heading {
  S cos_psi{};
  S sin_psi{};
  /// cos and sin of psi_rad (one m::sincos).
  static Heading of(S psi_rad) {
    Heading h;
    m::sincos(psi_rad, h.sin_psi, h.cos_psi);
    return h;
  }
};

/// eps-point q_eps = [x, y] + eps [cos psi, sin psi] (eq:control_ref_position), cos/sin given.
template <class S>
Vec2<S> eps_point(S x_m, S y_m, const Heading<S>& h, S eps_m) {
  return Vec2<S>(x_m + eps_m * h.cos_psi, y_m + eps_m * h.sin_psi);
}

/// eps-point q_eps = [x, y] + eps [cos psi, sin psi] (eq:control_ref_position).
template <class S>
Vec2<S> eps_point(S x_m, S y_m, S psi_rad, S eps_m) {
  return eps_point<S>(x_m, y_m, Heading<S>::of(psi_rad), eps_m);
}

/// R_eps = [[cos psi, -eps sin psi], [sin psi, eps cos psi]] (eq:eps_matrix_definitions), cos/sin given.
template <class S>
Mat2<S> r_eps(const Heading<S>& h, S eps_m) {
  const S cp = h.cos_psi, sp = h.sin_psi;
  Mat2<S> R;
  R << cp, -eps_m * sp, sp, eps_m * cp;
  return R;
}

/// R_eps = [[cos psi, -eps sin psi], [sin psi, eps cos psi]] (eq:eps_matrix_definitions).
template <class S>
Mat2<S> r_eps(S psi_rad, S eps_m) {
  return r_eps<S>(Heading<S>::of(psi_rad), eps_m);
}

/// TRUE inverse R_eps^-1 = [[cos psi, sin psi], [-sin psi / eps, cos psi / eps]]
/// (lem:converge_unicycle). Erratum: the paper prints [[cos, -sin/eps], [sin, cos/eps]],
/// which is not the inverse of R_eps (NOTES.md erratum 1); with it the eps-point does not
/// follow its reference. det R_eps = eps, so eps > 0 is required.
template <class S>
Mat2<S> r_eps_inv(const Heading<S>& h, S eps_m) {
  const S cp = h.cos_psi, sp = h.sin_psi;
  Mat2<S> Ri;
  Ri << cp, sp, -sp / eps_m, cp / eps_m;
  return Ri;
}

/// R_eps^-1 of psi_rad (the overload above with cos/sin taken here).
template <class S>
Mat2<S> r_eps_inv(S psi_rad, S eps_m) {
  return r_eps_inv<S>(Heading<S>::of(psi_rad), eps_m);
}

/// omega_hat = [[0, -eps omega], [omega / eps, 0]] (eq:eps_matrix_definitions).
template <class S>
Mat2<S> omega_hat(S omega_rad_s, S eps_m) {
  Mat2<S> W;
  W << c<S>(0), -eps_m * omega_rad_s, omega_rad_s / eps_m, c<S>(0);
  return W;
}

/// eps-point velocity qdot_eps = R_eps [v, omega] (eq:derivative_control_input), cos/sin given.
template <class S>
Vec2<S> eps_point_velocity(const Heading<S>& h, S v_m_s, S omega_rad_s, S eps_m) {
  return r_eps<S>(h, eps_m) * Vec2<S>(v_m_s, omega_rad_s);
}

/// eps-point velocity qdot_eps = R_eps [v, omega] (eq:derivative_control_input).
template <class S>
Vec2<S> eps_point_velocity(S psi_rad, S v_m_s, S omega_rad_s, S eps_m) {
  return eps_point_velocity<S>(Heading<S>::of(psi_rad), v_m_s, omega_rad_s, eps_m);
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
Vec2<S> eps_unicycle_input(const Heading<S>& h, S v_m_s, S omega_rad_s, S eps_m, const Vec2<S>& u_eps_m_s2) {
  return r_eps_inv<S>(h, eps_m) * u_eps_m_s2 - omega_hat<S>(omega_rad_s, eps_m) * Vec2<S>(v_m_s, omega_rad_s);
}

/// eps_unicycle_input of psi_rad (the overload above with cos/sin taken here).
template <class S>
Vec2<S> eps_unicycle_input(S psi_rad, S v_m_s, S omega_rad_s, S eps_m, const Vec2<S>& u_eps_m_s2) {
  return eps_unicycle_input<S>(Heading<S>::of(psi_rad), v_m_s, omega_rad_s, eps_m, u_eps_m_s2);
}

}  // namespace control
}  // namespace ztrack
