// Unicycle with acceleration inputs (eq:unicycle_dynamics).
#pragma once

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"

namespace ztrack {
namespace model {

/// Indices of the unicycle state [x, y, psi, v, omega] (eq:unicycle_dynamics).
struct UnicycleIndex {
  enum : int { x_m = 0, y_m = 1, psi_rad = 2, v_m_s = 3, omega_rad_s = 4, size = 5 };
};

template <class S> using UnicycleStateVec = VecN<S, 5>;

/// State derivative of the unicycle, [v cos psi, v sin psi, omega, a, alpha] (eq:unicycle_dynamics).
template <class S>
UnicycleStateVec<S> unicycle_derivative(const UnicycleStateVec<S>& x, S a_m_s2, S alpha_rad_s2) {
  UnicycleStateVec<S> xd;
  const S psi = x(UnicycleIndex::psi_rad);
  const S v = x(UnicycleIndex::v_m_s);
  xd(UnicycleIndex::x_m) = v * m::cos(psi);
  xd(UnicycleIndex::y_m) = v * m::sin(psi);
  xd(UnicycleIndex::psi_rad) = x(UnicycleIndex::omega_rad_s);
  xd(UnicycleIndex::v_m_s) = a_m_s2;
  xd(UnicycleIndex::omega_rad_s) = alpha_rad_s2;
  return xd;
}

/// Unicycle with held inputs [a, alpha] as a functor for rk4_step (eq:unicycle_dynamics).
template <class S>
struct UnicycleModel {
  S a_m_s2{};
  S alpha_rad_s2{};
  /// xdot of eq:unicycle_dynamics at state x for the held inputs.
  UnicycleStateVec<S> operator()(const UnicycleStateVec<S>& x) const {
    return unicycle_derivative<S>(x, a_m_s2, alpha_rad_s2);
  }
};

}  // namespace model
}  // namespace ztrack
