// ECU configuration files (see ecu_config.hpp, docs/ecu-config.md).
#include "ztrack/config/ecu_config.hpp"

#include <cmath>

#include "ztrack/can/messages.hpp"
#include "ztrack/config/json_fields.hpp"
#include "ztrack/config/sections.hpp"

namespace ztrack {
namespace config {

namespace {

constexpr const char* kKind = "ecu-config";

std::int64_t seconds_to_us(double s) { return static_cast<std::int64_t>(std::llround(s * 1e6)); }

}  // namespace

bool set_ecu_rate(EcuProgramConfig& c, double rate_hz, std::string& error) {
  if (!std::isfinite(rate_hz) || rate_hz < kMinControlHz || rate_hz > kMaxControlHz) {
    error = std::string(kKind) + ": rates.control_hz must be in [10, 10000]";
    return false;
  }
  c.rate_hz = rate_hz;
  c.app.period_us = static_cast<std::int64_t>(std::llround(1e6 / rate_hz));
  return true;
}

bool parse_ecu_config(const std::string& text, EcuProgramConfig& out, std::string& error) {
  error.clear();
  nlohmann::json root;
  if (!parse_json_object(text, kKind, root, error)) return false;
  EcuProgramConfig c;
  std::string err;
  JsonFields top(root, "", kKind, err);
  top.string("name", c.name, true);

  if (const nlohmann::json* can = top.object("can", false)) {
    JsonFields f = top.child(*can, "can");
    if (f.string("interface", c.can_interface, false) && f.has("interface") &&
        (c.can_interface.empty() || c.can_interface.size() >= 16)) {
      f.fail(f.name("interface") + " must be an interface name of 1 to 15 characters");
    }
  }

  if (const nlohmann::json* r = top.object("rates", true)) {
    JsonFields f = top.child(*r, "rates");
    double hz = 100.0;
    if (f.number("control_hz", hz, true, kMinControlHz, kMaxControlHz, false, "in [10, 10000]")) set_ecu_rate(c, hz, err);
    double every = 1.0;
    f.integer("status_every_n_steps", every, false, 1.0, 1000.0, "an integer in [1, 1000]");
    c.status_every_n_steps = static_cast<std::uint32_t>(every);
  }

  if (const nlohmann::json* v = top.object("vehicle", true)) {
    JsonFields f = top.child(*v, "vehicle");
    read_vehicle_limits(f, c.app.vehicle);
  }

  if (const nlohmann::json* ctl = top.object("controller", true)) {
    JsonFields f = top.child(*ctl, "controller");
    read_controller_law(f, c.app, false);
    check_actuator_model_fits(f, c.app);
  }

  if (const nlohmann::json* a = top.object("actuators", false)) {
    JsonFields f = top.child(*a, "actuators");
    f.number("max_jerk_m_s3", c.max_jerk_m_s3, false, 0.0, 1000.0, true, "in (0, 1000]");
  }

  if (const nlohmann::json* s = top.object("supervisor", false)) {
    JsonFields f = top.child(*s, "supervisor");
    f.number("tracking_error_limit_m", c.tracking_error_limit_m, false, 0.0, 1000.0, true, "in (0, 1000]");
    f.number("standstill_speed_m_s", c.standstill_speed_m_s, false, 0.0, 5.0, true, "in (0, 5]");
    double n = c.max_outside_region_steps;
    if (f.integer("max_outside_region_steps", n, false, 0.0, 65535.0, "an integer in [0, 65535]")) {
      c.max_outside_region_steps = static_cast<std::uint16_t>(n);
    }
    n = c.max_consecutive_counter_errors;
    if (f.integer("max_consecutive_counter_errors", n, false, 0.0, 15.0, "an integer in [0, 15]")) {
      c.max_consecutive_counter_errors = static_cast<std::uint8_t>(n);
    }
    n = c.resync_frames;
    if (f.integer("resync_frames", n, false, 1.0, 15.0, "an integer in [1, 15]")) {
      c.resync_frames = static_cast<std::uint8_t>(n);
    }
    n = c.max_step_gap_periods;
    if (f.integer("max_step_gap_periods", n, false, 2.0, 1000.0, "an integer in [2, 1000]")) {
      c.max_step_gap_periods = static_cast<std::uint32_t>(n);
    }
    f.number("pose_jump_max_m", c.pose_jump_max_m, false, 0.0, 100.0, true, "in (0, 100]");
    f.number("pose_jump_max_rad", c.pose_jump_max_rad, false, 0.0, 3.2, true, "in (0, 3.2]");
  }

  if (const nlohmann::json* t = top.object("timeouts", false)) {
    JsonFields f = top.child(*t, "timeouts");
    double margin_s = 2.0, shutdown_s = 5.0;
    // Lower bound 1 us, not (0: a positive value below half a microsecond rounds to 0 us, which
    // the supervisor (safe_stop_margin_us > 0) and the shutdown wait refuse.
    if (f.number("safe_stop_margin_s", margin_s, false, 1e-6, 60.0, false, "in [1e-6, 60]")) {
      c.safe_stop_margin_us = seconds_to_us(margin_s);
    }
    if (f.number("shutdown_s", shutdown_s, false, 1e-6, 600.0, false, "in [1e-6, 600]")) {
      c.shutdown_max_us = seconds_to_us(shutdown_s);
    }
  }

  if (const nlohmann::json* rs = top.object("routes", false)) {
    JsonFields f = top.child(*rs, "routes");
    RoutesConfig& q = c.routes;
    f.boolean("enabled", q.enabled, false);
    f.string("key_file", q.key_file, q.enabled);
    f.string("counter_file", q.counter_file, q.enabled);
    double n = q.block_size;
    if (f.integer("isotp_block_size", n, false, 0.0, 255.0, "an integer in [0, 255]")) {
      q.block_size = static_cast<std::uint8_t>(n);
    }
    n = static_cast<double>(q.stmin_us);
    if (f.integer("isotp_stmin_us", n, false, 0.0, 127000.0, "an integer in [0, 127000]")) {
      q.stmin_us = static_cast<std::int64_t>(n);
    }
    f.boolean("engage_from_anywhere", q.plan.engage_from_anywhere, false);
    f.number("on_start_max_m", q.plan.on_start_max_m, false, 0.0, 100.0, true, "in (0, 100]");
    f.number("on_start_max_rad", q.plan.on_start_max_rad, false, 0.0, 3.2, true, "in (0, 3.2]");
    f.number("join_lead_s", q.plan.join_lead_s, false, 0.0, 60.0, false, "in [0, 60]");
    f.number("join_lead_min_m", q.plan.join_lead_min_m, false, 0.0, 1000.0, true, "in (0, 1000]");
  }

  // With routes over CAN the start-up route is optional: without waypoints the ECU waits in INIT.
  if (const nlohmann::json* r = top.object("route", !c.routes.enabled)) {
    JsonFields f = top.child(*r, "route");
    std::string source = "config";
    if (f.string("source", source, false) && source != "config") {
      f.fail(f.name("source") +
             " must be \"config\" (the waypoints of this file are the only route source of this ECU; got \"" +
             source + "\")");
    }
    const bool no_waypoints = c.routes.enabled && (!f.has("waypoints") || (f.at("waypoints").is_array() &&
                                                                           f.at("waypoints").empty()));
    if (no_waypoints) {
      c.has_start_route = false;
      f.number("tracking_s", c.tracking_s, false, 0.0, 3600.0, true, "in (0, 3600]");
    } else {
      read_route(f, c.app.vehicle, c.route);
      f.number("tracking_s", c.tracking_s, true, 0.0, 3600.0, true, "in (0, 3600]");
    }
  } else {
    c.has_start_route = false;
  }

  if (!err.empty()) {
    error = err;
    return false;
  }
  out = std::move(c);
  return true;
}

bool load_ecu_config(const std::string& path, EcuProgramConfig& out, std::string& error) {
  std::string text;
  if (!read_text_file(path, kKind, text, error)) return false;
  return parse_ecu_config(text, out, error);
}

std::string to_json_text(const EcuProgramConfig& c) {
  using json = nlohmann::ordered_json;  // the fields in the order of docs/ecu-config.md
  json j = json::object();
  j["name"] = c.name;
  if (!c.can_interface.empty()) j["can"] = {{"interface", c.can_interface}};
  j["rates"] = {{"control_hz", c.rate_hz}, {"status_every_n_steps", c.status_every_n_steps}};
  const auto& v = c.app.vehicle;
  j["vehicle"] = {{"wheelbase_m", v.wheelbase_m},
                  {"max_steer_rad", v.max_steer_rad},
                  {"max_steer_rate_rad_s", v.max_steer_rate_rad_s},
                  {"max_accel_m_s2", v.max_accel_m_s2},
                  {"brake_accel_m_s2", v.brake_accel_m_s2},
                  {"v_min_steer_m_s", v.v_min_steer_m_s}};
  j["controller"] = {{"type", app::to_string(c.app.controller)},
                     {"eps_m", c.app.eps.eps_m},
                     {"k_p", c.app.eps.k_p},
                     {"k_d", c.app.eps.k_d},
                     {"v_min_ref_m_s", c.app.eps.v_min_ref_m_s},
                     {"discretisation", app::to_string(c.app.discretisation)}};
  if (c.app.compensate_actuators) {
    const auto& am = c.app.actuator;
    j["controller"]["actuator_model"] = {{"delay_steer_s", am.delay_steer_s},
                                         {"tau_steer_s", am.tau_steer_s},
                                         {"delay_accel_s", am.delay_accel_s},
                                         {"tau_accel_s", am.tau_accel_s}};
  }
  j["actuators"] = {{"max_jerk_m_s3", c.max_jerk_m_s3}};
  j["supervisor"] = {{"tracking_error_limit_m", c.tracking_error_limit_m},
                     {"standstill_speed_m_s", c.standstill_speed_m_s},
                     {"max_outside_region_steps", c.max_outside_region_steps},
                     {"max_consecutive_counter_errors", c.max_consecutive_counter_errors},
                     {"resync_frames", c.resync_frames},
                     {"max_step_gap_periods", c.max_step_gap_periods},
                     {"pose_jump_max_m", c.pose_jump_max_m},
                     {"pose_jump_max_rad", c.pose_jump_max_rad}};
  j["timeouts"] = {{"safe_stop_margin_s", static_cast<double>(c.safe_stop_margin_us) * 1e-6},
                   {"shutdown_s", static_cast<double>(c.shutdown_max_us) * 1e-6}};
  json wps = json::array();
  for (std::size_t i = 0; c.has_start_route && i < c.route.waypoints.size(); ++i) {
    const auto& w = c.route.waypoints[i];
    json e = {w.x_m, w.y_m, w.psi_rad};
    if (i < c.route.leg_planners.size()) e.push_back(to_string(c.route.leg_planners[i]));
    wps.push_back(e);
  }
  j["route"] = {{"source", "config"},
                {"waypoints", wps},
                {"speed_m_s", c.route.speed_m_s},
                {"kappa_max_per_m", c.route.kappa_max_per_m},
                {"sigma_max_per_m2", c.route.sigma_max_per_m2},
                {"tracking_s", c.tracking_s}};
  // The planner and the cusp dwell only when they are not the defaults (older files stay as they were).
  if (c.route.planner != RoutePlanner::CcDubins) j["route"]["planner"] = to_string(c.route.planner);
  if (c.route.has_profile) {
    const auto& p = c.route.profile;
    j["route"]["profile"] = {{"v_start_m_s", p.v_start_m_s},       {"stop_at_end", p.stop_at_end},
                             {"accel_max_m_s2", p.accel_max_m_s2}, {"decel_max_m_s2", p.decel_max_m_s2},
                             {"jerk_max_m_s3", p.jerk_max_m_s3},   {"lat_accel_max_m_s2", p.lat_accel_max_m_s2}};
    if (p.cusp_dwell_s != trajectory::ProfileLimits<double>{}.cusp_dwell_s) {
      j["route"]["profile"]["cusp_dwell_s"] = p.cusp_dwell_s;
    }
  }
  if (c.routes.enabled) {
    const RoutesConfig& q = c.routes;
    j["routes"] = {{"enabled", true},
                   {"key_file", q.key_file},
                   {"counter_file", q.counter_file},
                   {"isotp_block_size", q.block_size},
                   {"isotp_stmin_us", q.stmin_us},
                   {"engage_from_anywhere", q.plan.engage_from_anywhere},
                   {"on_start_max_m", q.plan.on_start_max_m},
                   {"on_start_max_rad", q.plan.on_start_max_rad},
                   {"join_lead_s", q.plan.join_lead_s},
                   {"join_lead_min_m", q.plan.join_lead_min_m}};
  }
  return j.dump(2) + "\n";
}

ecu::EcuConfig<double> ecu_app_config(const EcuProgramConfig& c) {
  using St = can::gen::SteeringCmd<double>;
  using Ac = can::gen::AccelCmd<double>;
  ecu::EcuConfig<double> e;
  const auto& v = c.app.vehicle;
  e.period_us = c.app.period_us;
  // |command| limits: the vehicle's, inside the DBC's symmetric-or-not signal ranges
  e.limits.max_steer_rad = std::fmin(v.max_steer_rad, std::fmin(St::kSteerAngleCmd.max, -St::kSteerAngleCmd.min));
  e.limits.max_steer_rate_rad_s =
      std::fmin(v.max_steer_rate_rad_s, std::fmin(St::kSteerRateCmd.max, -St::kSteerRateCmd.min));
  e.limits.max_accel_m_s2 = std::fmin(v.max_accel_m_s2, Ac::kAccelReq.max);
  e.limits.min_accel_m_s2 = std::fmax(-std::fmax(v.max_accel_m_s2, v.brake_accel_m_s2), Ac::kAccelReq.min);
  e.limits.max_jerk_m_s3 = c.max_jerk_m_s3;
  // SAFE_STOP brakes at the vehicle's deceleration, inside what ACCEL_REQ can carry (EcuApp refuses
  // a stop deceleration beyond -min_accel).
  e.supervisor.safe_stop_decel_m_s2 = std::fmin(v.brake_accel_m_s2, -e.limits.min_accel_m_s2);
  e.supervisor.standstill_speed_m_s = c.standstill_speed_m_s;
  e.supervisor.safe_stop_margin_us = c.safe_stop_margin_us;
  e.tracking_error_limit_m = c.tracking_error_limit_m;
  e.max_outside_region_steps = c.max_outside_region_steps;
  e.max_consecutive_counter_errors = c.max_consecutive_counter_errors;
  e.resync_frames = c.resync_frames;
  e.status_every_n_steps = c.status_every_n_steps;
  e.max_step_gap_us = static_cast<std::int64_t>(c.max_step_gap_periods) * c.app.period_us;
  e.pose_check.max_position_dev_m = c.pose_jump_max_m;
  e.pose_check.max_heading_dev_rad = c.pose_jump_max_rad;
  e.pose_check.wheelbase_m = v.wheelbase_m;
  return e;
}

}  // namespace config
}  // namespace ztrack
