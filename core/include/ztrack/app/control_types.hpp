// Plain data of a controller step: which controller, its parameters, what it measures
// and what it commands. Shared by the product controller (app/tracking_controller.hpp),
// the evaluation baselines (eval/), the ECU, the simulator and the tests. The baselines'
// own gains (pure pursuit, Stanley, speed loop) are not here: eval/baseline_params.hpp.
#pragma once

#include <cstdint>

#include "ztrack/math/scalar.hpp"
#include "ztrack/math/vec.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace app {

/// The tracking law a controller runs: the product's two eps variants
/// (app::TrackingController) or an evaluation baseline (eval::, simulator only).
enum class ControllerType : std::uint8_t {
  ZeroErrorEps,  ///< eps-tracking of the eps-trajectory (thm:eps-path-tracking)
  PlainEps,      ///< eps-tracking of x_r itself (lem:converge_unicycle): error -> eps
  PurePursuit,   ///< geometric, rear axle (not in the paper; Coulter 1992)
  Stanley,       ///< geometric, front axle (not in the paper; Hoffmann et al. 2007)
};

/// How the continuous control law is sampled by the held (ZOH) actuator command.
enum class Discretisation : std::uint8_t {
  Zoh,       ///< law evaluated at the sample time t_k and held over [t_k, t_k + T)
  Midpoint,  ///< law evaluated at t_k + T/2 on the state predicted there (docs/discretisation.md)
};

/// Stable lower-case name of a controller type, as in scenario files.
constexpr const char* to_string(ControllerType t) {
  switch (t) {
    case ControllerType::ZeroErrorEps: return "zero_error_eps";
    case ControllerType::PlainEps: return "plain_eps";
    case ControllerType::PurePursuit: return "pure_pursuit";
    case ControllerType::Stanley: return "stanley";
  }
  return "unknown";
}

/// Stable lower-case name of a discretisation, as in scenario files.
constexpr const char* to_string(Discretisation d) {
  return d == Discretisation::Zoh ? "zoh" : "midpoint";
}

namespace detail {
constexpr bool str_eq(const char* a, const char* b) {
  if (a == nullptr || b == nullptr) return false;
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}
}  // namespace detail

/// Parses a controller name written by to_string(); false (out unchanged) if unknown.
constexpr bool parse_controller_type(const char* name, ControllerType& out) {
  const ControllerType all[] = {ControllerType::ZeroErrorEps, ControllerType::PlainEps,
                                ControllerType::PurePursuit, ControllerType::Stanley};
  for (ControllerType t : all) {
    if (detail::str_eq(name, to_string(t))) {
      out = t;
      return true;
    }
  }
  return false;
}

/// Parses "zoh" or "midpoint"; false (out unchanged) if unknown.
constexpr bool parse_discretisation(const char* name, Discretisation& out) {
  if (detail::str_eq(name, "zoh")) {
    out = Discretisation::Zoh;
    return true;
  }
  if (detail::str_eq(name, "midpoint")) {
    out = Discretisation::Midpoint;
    return true;
  }
  return false;
}

/// Vehicle geometry and actuator limits the command is saturated to.
template <class S>
struct VehicleLimits {
  S wheelbase_m{c<S>(2.5)};             ///< L of eq:ackermann_dynamic_state_equations
  S max_steer_rad{c<S>(0.6)};           ///< |phi| limit
  S max_steer_rate_rad_s{c<S>(2.0)};    ///< |xi| limit
  S max_accel_m_s2{c<S>(4.0)};          ///< |a| limit
  S brake_accel_m_s2{c<S>(2.0)};        ///< deceleration of the safe command (positive)
  S v_min_steer_m_s{c<S>(0.1)};         ///< below this speed eq:bicycle-angular-accel is not used
};

/// Eps-tracker gains (lem:expo-point-control with K = [k_p I, k_d I]).
template <class S>
struct EpsGains {
  S eps_m{c<S>(5.0)};          ///< eps of eq:control_ref_position
  S k_p{c<S>(1.0)};            ///< position gain, 1/s^2
  S k_d{c<S>(2.0)};            ///< velocity gain, 1/s
  S v_min_ref_m_s{c<S>(0.1)};  ///< references slower than this are refused (NOTES 7)
};

/// The controller's model of its actuators (docs/actuator-dynamics.md): each channel follows
/// its command through a dead time and a first-order lag, e^(-d s) / (tau s + 1); every field
/// in [0, 1] s. Used by the product controller when ControllerParams::compensate_actuators.
template <class S>
struct ActuatorModel {
  S delay_steer_s{S(0)};  ///< dead time of the steering command
  S tau_steer_s{S(0)};    ///< lag of the steering angle behind its (delayed) setpoint
  S delay_accel_s{S(0)};  ///< dead time of the acceleration command
  S tau_accel_s{S(0)};    ///< lag of the acceleration behind its (delayed) command
};

/// Everything a controller is configured with, once, before start(). The product uses
/// all of it (controller: ZeroErrorEps or its variant PlainEps); the baselines use the
/// period and the vehicle limits (their gains: eval::BaselineParams).
template <class S>
struct ControllerParams {
  ControllerType controller{ControllerType::ZeroErrorEps};
  Discretisation discretisation{Discretisation::Midpoint};  ///< eps controllers only
  std::int64_t period_us{10000};  ///< task period T (the controller runs every period_us)
  EpsGains<S> eps{};              ///< eps controllers only
  VehicleLimits<S> vehicle{};
  /// Compensate `actuator` (controller.actuator_model given); false: nothing compensated.
  bool compensate_actuators{false};
  ActuatorModel<S> actuator{};    ///< eps controllers only, when compensate_actuators
};

/// What a controller measures each period (rear axle, heading, speed, steering angle).
template <class S>
struct Measurement {
  S x_m{};
  S y_m{};
  S psi_rad{};
  S v_m_s{};
  S steer_rad{};
};

/// What a controller commands each period; held until the next step.
template <class S>
struct ActuatorCommand {
  S steer_rad{};         ///< steering angle at the end of the period, within +-max_steer
  S steer_rate_rad_s{};  ///< steering rate xi over the period, within +-max_steer_rate
  S accel_m_s2{};        ///< longitudinal acceleration a, within +-max_accel
  /// Gear (direction of travel) asked for: +1 forward (speed >= 0), -1 reverse (speed <= 0).
  /// The vehicle engages it only at standstill; a is the signed dv/dt in either gear.
  std::int8_t gear{1};
};

/// Diagnostics of one step, for logs and monitors.
template <class S>
struct ControllerDiagnostics {
  S t_s{};                                 ///< time since start, seconds
  Vec2<S> x_r_m{Vec2<S>::Zero()};          ///< reference x_r(t)
  Vec2<S> q_eps_m{Vec2<S>::Zero()};        ///< control point: eps-point (eq:control_ref_position), rear axle (PP), front axle (Stanley)
  Vec2<S> q_eps_r_m{Vec2<S>::Zero()};      ///< its target: eps-trajectory (eq:eps-trajectory), x_r (plain), goal/foot point (PP/Stanley)
  S error_m{};                             ///< |x - x_r(t)|, rear axle to the time-indexed reference
  bool in_proven_region{false};            ///< |psi_eps_r - psi| < pi/2 (thm:eps-path-tracking)
  bool steer_saturated{false};             ///< steering angle or rate limit active
  bool accel_saturated{false};             ///< acceleration limit active
  bool steering_mapped{true};              ///< eq:bicycle-angular-accel was applied (speed high enough)
  bool goal_reached{false};                ///< stopped on the goal of a profiled reference (standstill held)
};

/// One step's command, its Status (Ok, or the reason for a safe/degraded command) and diagnostics.
template <class S>
struct ControllerOutput {
  ActuatorCommand<S> cmd{};
  bool standstill{false};  ///< standstill request: hold the vehicle at rest (brake held, no creeping)
  Status status{Status::NotReady};
  ControllerDiagnostics<S> diag{};
};

}  // namespace app
}  // namespace ztrack
