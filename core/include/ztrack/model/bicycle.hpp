// Ackermann (kinematic bicycle) model with acceleration and steering-rate inputs
// (eq:ackermann_dynamic_state_equations).
#pragma once

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"

namespace ztrack {
namespace model {

/// Indices of the bicycle state [x, y, psi, v, phi] (eq:ackermann_dynamic_state_equations).
struct BicycleIndex {
  enum : int { x_m = 0, y_m = 1, psi_rad = 2, v_m_s = 3, phi_rad = 4, size = 5 };
};

template <class S> using BicycleStateVec = VecN<S, 5>;

/// State derivative [v cos psi, v sin psi, v tan(phi)/L, a, xi] (eq:ackermann_dynamic_state_equations).
template <class S>
BicycleStateVec<S> bicycle_derivative(const BicycleStateVec<S>& x, S wheelbase_m, S a_m_s2,
                                      S xi_rad_s) {
  BicycleStateVec<S> xd;
  const S psi = x(BicycleIndex::psi_rad);
  const S v = x(BicycleIndex::v_m_s);
  S sp, cp;
  m::sincos(psi, sp, cp);
  xd(BicycleIndex::x_m) = v * cp;
  xd(BicycleIndex::y_m) = v * sp;
  xd(BicycleIndex::psi_rad) = v / wheelbase_m * m::tan(x(BicycleIndex::phi_rad));
  xd(BicycleIndex::v_m_s) = a_m_s2;
  xd(BicycleIndex::phi_rad) = xi_rad_s;
  return xd;
}

/// Bicycle with wheelbase L and held inputs [a, xi] as a functor for rk4_step
/// (eq:ackermann_dynamic_state_equations).
template <class S>
struct BicycleModel {
  S wheelbase_m{};
  S a_m_s2{};
  S xi_rad_s{};
  /// xdot of eq:ackermann_dynamic_state_equations at state x for the held inputs.
  BicycleStateVec<S> operator()(const BicycleStateVec<S>& x) const {
    return bicycle_derivative<S>(x, wheelbase_m, a_m_s2, xi_rad_s);
  }
};

}  // namespace model
}  // namespace ztrack
