// From unicycle inputs (a, alpha) to bicycle inputs (a, xi)
// (eq:acker_angular_accel, eq:bicycle-angular-accel), with a defined low-speed mode.
//
// eq:bicycle-angular-accel divides by v. Below |v| < v_min_steer the map is not used:
// the command keeps the tracker's acceleration and drives the steering angle, at a
// bounded rate, toward the feed-forward angle
//     phi_ff = atan(L omega_ref / v_ff),  omega_ref = omega_r + alpha tau,  tau = 1/gain,
// i.e. the yaw rate the reference needs plus the turn the tracker asks for (alpha) over
// one steering time constant, realised at v_ff = max(v, v_min_steer) going forward and
// v_ff = -v_min_steer when reversing (or at rest with a < 0). With alpha = 0 this is the
// plain feed-forward angle atan(L omega_r / max(v, v_min)). Without the alpha term a
// vehicle at rest facing away from its reference straightens its wheels and can fail to
// converge (a start 80 degrees off on the test circle did). The status is
// Status::SpeedTooLowForSteering with steering_mapped = false, meaning "valid, degraded"
// command: a vehicle at rest can start and the exact map takes over once |v| >= v_min_steer.
#pragma once

#include "ztrack/control/tracker_output.hpp"
#include "ztrack/control/vehicle_state.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace control {

/// Bicycle geometry and steering-actuator limits for map_to_bicycle.
template <class S>
struct BicycleParams {
  S wheelbase_m{};                       ///< L > 0
  S v_min_steer_m_s{};                   ///< |v| below this: eq:bicycle-angular-accel not used (> 0)
  S max_steer_rad{};                     ///< |phi| limit, in (0, pi/2)
  S max_steer_rate_rad_s{};              ///< |xi| limit, > 0
  S low_speed_steer_gain_per_s{c<S>(4)}; ///< low-speed mode: xi = gain (phi_ff - phi), tau = 1/gain; > 0
};

/// Bicycle command. status: Ok (exact map), SpeedTooLowForSteering (valid low-speed command,
/// see file comment), or an error (then a = xi = 0).
template <class S>
struct BicycleCommand {
  S a_m_s2{};
  S xi_rad_s{};
  Status status{Status::NotReady};
  bool steering_mapped{false};  ///< xi came from eq:bicycle-angular-accel
  bool saturated{false};        ///< xi was limited by max_steer_rate or max_steer
};

/// Angular acceleration of the bicycle alpha = a tan(phi)/L + v xi / (L cos^2 phi)
/// (eq:acker_angular_accel).
template <class S>
S bicycle_angular_accel(S a_m_s2, S xi_rad_s, S v_m_s, S phi_rad, S wheelbase_m) {
  const S cp = m::cos(phi_rad);
  return a_m_s2 / wheelbase_m * m::tan(phi_rad) + v_m_s / wheelbase_m * xi_rad_s / (cp * cp);
}

/// Steering rate xi = cos^2(phi) (L alpha - a tan phi) / v (eq:bicycle-angular-accel).
/// Precondition v != 0; map_to_bicycle guards it with v_min_steer.
template <class S>
S bicycle_steering_rate(S a_m_s2, S alpha_rad_s2, S v_m_s, S phi_rad, S wheelbase_m) {
  const S cp = m::cos(phi_rad);
  return cp * cp * (wheelbase_m * alpha_rad_s2 - a_m_s2 * m::tan(phi_rad)) / v_m_s;
}

/// Ok iff the bicycle parameters are finite and in range, else InvalidArgument.
template <class S>
Status validate(const BicycleParams<S>& p) {
  const bool finite = m::isfinite(p.wheelbase_m) && m::isfinite(p.v_min_steer_m_s) &&
                      m::isfinite(p.max_steer_rad) && m::isfinite(p.max_steer_rate_rad_s) &&
                      m::isfinite(p.low_speed_steer_gain_per_s);
  if (!finite) return Status::InvalidArgument;
  if (!(p.wheelbase_m > c<S>(0)) || !(p.v_min_steer_m_s > c<S>(0)) ||
      !(p.max_steer_rad > c<S>(0)) || !(p.max_steer_rad < c<S>(0.5) * m::pi<S>()) ||
      !(p.max_steer_rate_rad_s > c<S>(0)) || !(p.low_speed_steer_gain_per_s > c<S>(0))) {
    return Status::InvalidArgument;
  }
  return Status::Ok;
}

/// Bicycle inputs (a, xi) for the tracker's unicycle inputs (eq:bicycle-angular-accel) with the
/// low-speed mode described at the top of this file; xi is limited to +-max_steer_rate and
/// never pushes |phi| beyond max_steer.
template <class S>
BicycleCommand<S> map_to_bicycle(const TrackerOutput<S>& t, const VehicleState<S>& x,
                                 const BicycleParams<S>& p) {
  BicycleCommand<S> cmd;
  cmd.status = validate<S>(p);
  if (cmd.status != Status::Ok) return cmd;
  if (!is_finite<S>(x)) {
    cmd.status = Status::NotFinite;
    return cmd;
  }
  if (t.status != Status::Ok) {
    cmd.status = t.status;
    return cmd;
  }
  if (!(m::isfinite(t.a_m_s2) && m::isfinite(t.alpha_rad_s2) && m::isfinite(t.omega_r_rad_s))) {
    cmd.status = Status::NotFinite;
    return cmd;
  }
  const S L = p.wheelbase_m;
  S xi = c<S>(0);
  if (m::abs(x.v_m_s) >= p.v_min_steer_m_s) {
    xi = bicycle_steering_rate<S>(t.a_m_s2, t.alpha_rad_s2, x.v_m_s, x.phi_rad, L);
    cmd.steering_mapped = true;
    cmd.status = Status::Ok;
  } else {
    // Yaw rate wanted one steering time constant ahead (see the file comment); reversing
    // turns the other way for the same steering angle, hence the signed v_ff.
    const S tau_s = c<S>(1) / p.low_speed_steer_gain_per_s;
    const S omega_ref = t.omega_r_rad_s + t.alpha_rad_s2 * tau_s;
    const bool backward = x.v_m_s < c<S>(0) || (x.v_m_s == c<S>(0) && t.a_m_s2 < c<S>(0));
    const S v_ff = backward ? -p.v_min_steer_m_s : m::max<S>(x.v_m_s, p.v_min_steer_m_s);
    const S phi_ff =
        m::clamp<S>(m::atan(L * omega_ref / v_ff), -p.max_steer_rad, p.max_steer_rad);
    xi = p.low_speed_steer_gain_per_s * (phi_ff - x.phi_rad);
    cmd.steering_mapped = false;
    cmd.status = Status::SpeedTooLowForSteering;
  }
  const S xi_lim = m::clamp<S>(xi, -p.max_steer_rate_rad_s, p.max_steer_rate_rad_s);
  S xi_out = xi_lim;
  if ((x.phi_rad >= p.max_steer_rad && xi_out > c<S>(0)) ||
      (x.phi_rad <= -p.max_steer_rad && xi_out < c<S>(0))) {
    xi_out = c<S>(0);
  }
  cmd.saturated = !(xi_out == xi);
  if (!m::isfinite(xi_out)) {
    cmd = BicycleCommand<S>{};
    cmd.status = Status::NotFinite;
    return cmd;
  }
  cmd.a_m_s2 = t.a_m_s2;
  cmd.xi_rad_s = xi_out;
  return cmd;
}

}  // namespace control
}  // namespace ztrack
