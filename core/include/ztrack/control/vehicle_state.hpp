// The measured vehicle state the trackers consume.
#pragma once

#include "ztrack/math/scalar.hpp"

namespace ztrack {
namespace control {

/// Rear-axle position, heading, speed, yaw rate and (bicycle) steering angle.
/// For a unicycle omega_rad_s is a state and phi_rad is unused; for a bicycle set
/// omega_rad_s = bicycle_yaw_rate(v, phi, L) (eq:ackermann_dynamic_state_equations).
template <class S>
struct VehicleState {
  S x_m{};
  S y_m{};
  S psi_rad{};
  S v_m_s{};
  S omega_rad_s{};
  S phi_rad{};
};

/// Bicycle yaw rate omega = v tan(phi) / L (eq:ackermann_dynamic_state_equations, row 3).
template <class S>
S bicycle_yaw_rate(S v_m_s, S phi_rad, S wheelbase_m) {
  return v_m_s * m::tan(phi_rad) / wheelbase_m;
}

/// True when every field of the state is finite.
template <class S>
bool is_finite(const VehicleState<S>& x) {
  return m::isfinite(x.x_m) && m::isfinite(x.y_m) && m::isfinite(x.psi_rad) &&
         m::isfinite(x.v_m_s) && m::isfinite(x.omega_rad_s) && m::isfinite(x.phi_rad);
}

/// Bicycle state with omega filled from v, phi and the wheelbase (eq:ackermann_dynamic_state_equations).
template <class S>
VehicleState<S> bicycle_vehicle_state(S x_m, S y_m, S psi_rad, S v_m_s, S phi_rad, S wheelbase_m) {
  return VehicleState<S>{x_m, y_m, psi_rad, v_m_s, bicycle_yaw_rate<S>(v_m_s, phi_rad, wheelbase_m),
                         phi_rad};
}

}  // namespace control
}  // namespace ztrack
