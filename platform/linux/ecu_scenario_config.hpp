// ztrack-ecu's ECU parameters derived from a scenario (host code, shared with tests).
#pragma once

#include <cmath>

#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/sim/reference_build.hpp"
#include "ztrack/sim/scenario.hpp"

namespace ztrack {
namespace platform {

/// ECU parameters from the scenario: period, actuator limits inside the DBC ranges,
/// safe-stop deceleration = the vehicle's brake deceleration, and a tracking-error trip
/// level that admits the scenario's own start offset (the paper's vehicle starts 9.4 m
/// off the path): error_limit_m if > 0, else max(2, 2 x start offset + 2) m.
inline ecu::EcuConfig<double> ecu_config_for(const sim::Scenario& s, const sim::SimTrajectory& traj,
                                             double error_limit_m) {
  ecu::EcuConfig<double> c;
  ReferenceDerivatives<double> r0;
  traj.evaluate(0.0, r0);
  const double offset_m = std::hypot(s.initial.x_m - r0.p_m.x(), s.initial.y_m - r0.p_m.y());
  c.tracking_error_limit_m = error_limit_m > 0 ? error_limit_m : std::fmax(2.0, 2.0 * offset_m + 2.0);
  const auto& v = s.app.vehicle;
  c.period_us = s.app.period_us;
  c.limits.max_steer_rad = std::fmin(v.max_steer_rad, 1.0);
  c.limits.max_steer_rate_rad_s = std::fmin(v.max_steer_rate_rad_s, 2.0);
  c.limits.max_accel_m_s2 = std::fmin(v.max_accel_m_s2, 5.0);
  c.limits.min_accel_m_s2 = -std::fmin(std::fmax(v.max_accel_m_s2, v.brake_accel_m_s2), 10.0);
  c.supervisor.safe_stop_decel_m_s2 = v.brake_accel_m_s2;
  return c;
}

}  // namespace platform
}  // namespace ztrack
