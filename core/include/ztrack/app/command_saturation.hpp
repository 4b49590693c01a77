// What every controller does around its law, written once: the common checks of its
// configuration, the checks and conversion of its measurement, the saturation of the
// command to the vehicle's limits and the safe command on bad input. Used by the product
// (app::TrackingController) and the evaluation baselines (eval::GeometricController).
#pragma once

#include <cstdint>

#include "ztrack/app/control_types.hpp"
#include "ztrack/app/gear_interlock.hpp"
#include "ztrack/control/bicycle_mapping.hpp"
#include "ztrack/control/vehicle_state.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace app {

/// Checks the period and the vehicle limits of p (wheelbase and steering limits through
/// control::validate(BicycleParams)) and gives the bicycle mapping's parameters and T in
/// seconds; InvalidArgument if any is out of range or not finite. Cost: a few compares.
template <class S>
Status configure_common(const ControllerParams<S>& p, control::BicycleParams<S>& bicycle, S& period_s) {
  const VehicleLimits<S>& v = p.vehicle;
  const bool finite = m::isfinite(v.max_accel_m_s2) && m::isfinite(v.brake_accel_m_s2);
  if (!finite || p.period_us <= 0 || p.period_us > 1000000 || !(v.max_accel_m_s2 > S(0)) ||
      !(v.brake_accel_m_s2 > S(0))) {
    return Status::InvalidArgument;
  }
  control::BicycleParams<S> bp;
  bp.wheelbase_m = v.wheelbase_m;
  bp.v_min_steer_m_s = v.v_min_steer_m_s;
  bp.max_steer_rad = v.max_steer_rad;
  bp.max_steer_rate_rad_s = v.max_steer_rate_rad_s;
  if (control::validate<S>(bp) != Status::Ok) return Status::InvalidArgument;
  bicycle = bp;
  period_s = m::seconds_from_us<S>(p.period_us);
  return Status::Ok;
}

/// The common entry of a step at t_us since t0_us: Ok with t_s = m::seconds_from_us(t_us - t0_us) and
/// the vehicle state x of eq:ackermann_dynamic_state_equations (steering angle clamped to
/// its limit); otherwise the reason for the safe command: NotReady (not started),
/// NotFinite (measurement), OutOfRange (t_us before t0_us).
template <class S>
Status begin_step(bool started, std::int64_t t_us, std::int64_t t0_us, const Measurement<S>& meas,
                  const VehicleLimits<S>& v, S& t_s, control::VehicleState<S>& x) {
  if (!started) return Status::NotReady;
  if (!(m::isfinite(meas.x_m) && m::isfinite(meas.y_m) && m::isfinite(meas.psi_rad) &&
        m::isfinite(meas.v_m_s) && m::isfinite(meas.steer_rad))) {
    return Status::NotFinite;
  }
  if (t_us < t0_us) return Status::OutOfRange;
  t_s = m::seconds_from_us<S>(t_us - t0_us);
  const S phi = m::clamp(meas.steer_rad, -v.max_steer_rad, v.max_steer_rad);
  x = control::bicycle_vehicle_state<S>(meas.x_m, meas.y_m, meas.psi_rad, meas.v_m_s, phi, v.wheelbase_m);
  return Status::Ok;
}

/// The safe command into out with status `why`: steering angle held (the measured one, else
/// last_steer_rad, else 0, within its limit), zero steering rate, braking at brake_accel toward
/// standstill (a = -brake, or +brake with gear -1 when the measured speed is finite and negative);
/// last_steer_rad becomes the held angle.
template <class S>
ControllerOutput<S>& safe_command(const VehicleLimits<S>& v, const Measurement<S>& meas, S& last_steer_rad,
                                  Status why, ControllerOutput<S>& out) {
  const S lim = v.max_steer_rad;
  const S held = m::isfinite(meas.steer_rad) ? meas.steer_rad : last_steer_rad;
  out.cmd.steer_rad = m::clamp(m::isfinite(held) ? held : S(0), -lim, lim);
  out.cmd.steer_rate_rad_s = S(0);
  const bool reversing = m::isfinite(meas.v_m_s) && meas.v_m_s < S(0);  // unknown speed: as forward
  out.cmd.accel_m_s2 = reversing ? v.brake_accel_m_s2 : -v.brake_accel_m_s2;
  out.cmd.gear = reversing ? std::int8_t(-1) : std::int8_t(1);
  out.status = why;
  last_steer_rad = out.cmd.steer_rad;
  return out;
}

/// The standstill hold in gear `gear` (+1 / -1) into out with status `why`: steering held, zero
/// rate (the steering does not move at standstill), braking at brake_accel against the measured
/// motion, or, at rest, holding in that gear (a = -brake forward, +brake reversing); the gear
/// through gear_interlock, so a vehicle still rolling the other way keeps its gear until it stops.
template <class S>
ControllerOutput<S>& standstill_command(const VehicleLimits<S>& v, const Measurement<S>& meas, S& last_steer_rad,
                                        std::int8_t gear, Status why, ControllerOutput<S>& out) {
  safe_command<S>(v, meas, last_steer_rad, why, out);
  const S vm = m::isfinite(meas.v_m_s) ? meas.v_m_s : S(0);
  std::int8_t g = gear < 0 ? std::int8_t(-1) : std::int8_t(1);
  S a = vm > S(0) ? -v.brake_accel_m_s2 : (vm < S(0) ? v.brake_accel_m_s2 : S(0));
  if (!(a != S(0))) a = g < 0 ? v.brake_accel_m_s2 : -v.brake_accel_m_s2;
  gear_interlock<S>(vm, g, a);
  out.cmd.gear = g;
  out.cmd.accel_m_s2 = a;
  out.standstill = true;
  return out;
}

/// Saturates the command (phi at t_k, steering rate xi, acceleration a) into out:
/// |xi| <= max_steer_rate, |phi + xi T| <= max_steer (the angle is not driven past its
/// limit within the period), |a| <= max_accel; sets the saturation flags of out.diag.
template <class S>
void saturate_command(const VehicleLimits<S>& v, S period_s, S phi, S xi, S a, ControllerOutput<S>& out) {
  const S T = period_s;
  S rate = m::clamp(xi, -v.max_steer_rate_rad_s, v.max_steer_rate_rad_s);
  const S hi = (v.max_steer_rad - phi) / T;
  const S lo = (-v.max_steer_rad - phi) / T;
  rate = m::clamp(rate, m::min(lo, S(0)), m::max(hi, S(0)));
  out.diag.steer_saturated = out.diag.steer_saturated || !(rate == xi);
  const S acc = m::clamp(a, -v.max_accel_m_s2, v.max_accel_m_s2);
  out.diag.accel_saturated = !(acc == a);
  out.cmd.steer_rate_rad_s = rate;
  out.cmd.accel_m_s2 = acc;
  out.cmd.steer_rad = m::clamp(phi + rate * T, -v.max_steer_rad, v.max_steer_rad);
}

}  // namespace app
}  // namespace ztrack
