// Extended Dubins model: constant speed, curvature driven by its time rate sigma
// (eq:extended_dubins). Note sigma here is d(kappa)/dt (1/(m s)); with sharpness
// per arc length sigma_s = dkappa/ds, sigma_t = v sigma_s (NOTES erratum 3).
#pragma once

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"

namespace ztrack {
namespace model {

/// Indices of the extended Dubins state [x, y, psi, kappa] (eq:extended_dubins).
struct ExtendedDubinsIndex {
  enum : int { x_m = 0, y_m = 1, psi_rad = 2, kappa_per_m = 3, size = 4 };
};

template <class S> using ExtendedDubinsStateVec = VecN<S, 4>;

/// State derivative [v cos psi, v sin psi, v kappa, sigma_t] (eq:extended_dubins).
template <class S>
ExtendedDubinsStateVec<S> extended_dubins_derivative(const ExtendedDubinsStateVec<S>& x, S v_m_s,
                                                     S sigma_per_m_s) {
  ExtendedDubinsStateVec<S> xd;
  const S psi = x(ExtendedDubinsIndex::psi_rad);
  xd(ExtendedDubinsIndex::x_m) = v_m_s * m::cos(psi);
  xd(ExtendedDubinsIndex::y_m) = v_m_s * m::sin(psi);
  xd(ExtendedDubinsIndex::psi_rad) = v_m_s * x(ExtendedDubinsIndex::kappa_per_m);
  xd(ExtendedDubinsIndex::kappa_per_m) = sigma_per_m_s;
  return xd;
}

/// Extended Dubins model with speed v and held curvature rate sigma_t as an rk4_step
/// functor (eq:extended_dubins).
template <class S>
struct ExtendedDubinsModel {
  S v_m_s{};
  S sigma_per_m_s{};
  /// xdot of eq:extended_dubins at state x.
  ExtendedDubinsStateVec<S> operator()(const ExtendedDubinsStateVec<S>& x) const {
    return extended_dubins_derivative<S>(x, v_m_s, sigma_per_m_s);
  }
};

}  // namespace model
}  // namespace ztrack
