// Unicycle pulling a trailer on a hitch of length d (eq:trailer_equations); used for the
// convergence analysis (the pulling phase of thm:eps-path-tracking).
#pragma once

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"

namespace ztrack {
namespace model {

/// Indices of the trailer state [x, y, psi, psi_t, v, omega] (eq:trailer_equations).
struct TrailerIndex {
  enum : int { x_m = 0, y_m = 1, psi_rad = 2, psi_t_rad = 3, v_m_s = 4, omega_rad_s = 5, size = 6 };
};

template <class S> using TrailerStateVec = VecN<S, 6>;

/// State derivative [v cos psi, v sin psi, omega, v/d sin(psi - psi_t), a, alpha]
/// (eq:trailer_equations).
template <class S>
TrailerStateVec<S> trailer_derivative(const TrailerStateVec<S>& x, S hitch_m, S a_m_s2,
                                      S alpha_rad_s2) {
  TrailerStateVec<S> xd;
  const S psi = x(TrailerIndex::psi_rad);
  const S v = x(TrailerIndex::v_m_s);
  xd(TrailerIndex::x_m) = v * m::cos(psi);
  xd(TrailerIndex::y_m) = v * m::sin(psi);
  xd(TrailerIndex::psi_rad) = x(TrailerIndex::omega_rad_s);
  xd(TrailerIndex::psi_t_rad) = v / hitch_m * m::sin(psi - x(TrailerIndex::psi_t_rad));
  xd(TrailerIndex::v_m_s) = a_m_s2;
  xd(TrailerIndex::omega_rad_s) = alpha_rad_s2;
  return xd;
}

/// Trailer position: hitch point x minus d along the trailer heading (eq:trailer_equations note).
template <class S>
Vec2<S> trailer_position(const TrailerStateVec<S>& x, S hitch_m) {
  const S psi_t = x(TrailerIndex::psi_t_rad);
  return Vec2<S>(x(TrailerIndex::x_m) - hitch_m * m::cos(psi_t),
                 x(TrailerIndex::y_m) - hitch_m * m::sin(psi_t));
}

/// Trailer model with hitch length d and held inputs [a, alpha] as an rk4_step functor
/// (eq:trailer_equations).
template <class S>
struct TrailerModel {
  S hitch_m{};
  S a_m_s2{};
  S alpha_rad_s2{};
  /// xdot of eq:trailer_equations at state x.
  TrailerStateVec<S> operator()(const TrailerStateVec<S>& x) const {
    return trailer_derivative<S>(x, hitch_m, a_m_s2, alpha_rad_s2);
  }
};

}  // namespace model
}  // namespace ztrack
