// Readers of the JSON sections that scenario files and ECU configuration files share:
// "vehicle" (limits), the controller law and its gains, and the route (waypoints and
// CC limits). One definition of each field's name, range and message for both kinds of
// file (docs/scenario-parameters.md, docs/ecu-config.md).
#pragma once

#include "ztrack/app/control_types.hpp"
#include "ztrack/config/json_fields.hpp"
#include "ztrack/config/route.hpp"
#include "ztrack/eval/baseline_params.hpp"

namespace ztrack {
namespace config {

/// vehicle.{wheelbase_m, max_steer_rad, max_steer_rate_rad_s, max_accel_m_s2} (required),
/// brake_accel_m_s2 (default max_accel / 2), v_min_steer_m_s (default 0.1).
void read_vehicle_limits(JsonFields& f, app::VehicleLimits<double>& out);

/// controller.{type (required), eps_m, k_p, k_d, v_min_ref_m_s, discretisation, actuator_model
/// {delay_steer_s, tau_steer_s, delay_accel_s, tau_accel_s} (optional, each in [0, 1] s)} into `app`
/// (not the period). type: zero_error_eps or plain_eps (the product, an ECU configuration),
/// or also pure_pursuit / stanley when allow_baselines (a simulator scenario).
void read_controller_law(JsonFields& f, app::ControllerParams<double>& app, bool allow_baselines);

/// Fails with a message naming the longer of controller.actuator_model.delay_steer_s and
/// delay_accel_s if that dead time needs more commands than the controller keeps
/// (app::kActuatorHistoryCapacity - 3 periods of app.period_us).
void check_actuator_model_fits(JsonFields& f, const app::ControllerParams<double>& app);

/// controller.{pure_pursuit.*, stanley.*, speed_loop.*} (all optional): the evaluation
/// baselines' gains, which only simulator scenarios carry.
void read_baseline_params(JsonFields& f, eval::BaselineParams<double>& b);

/// waypoints (2 to 16 [x_m, y_m, psi_rad]), speed_m_s, kappa_max_per_m (<= tan(max_steer) / L
/// of `vehicle`), sigma_max_per_m2 (all required).
void read_route(JsonFields& f, const app::VehicleLimits<double>& vehicle, RouteSpec& out);

}  // namespace config
}  // namespace ztrack
