// Scenario JSON parsing with field-naming error messages (the readers and the sections
// shared with the ECU configuration are ztrack_ecu_config's, platform/linux/config/).
#include "ztrack/sim/scenario.hpp"

#include <cmath>

#include "ztrack/config/json_fields.hpp"
#include "ztrack/config/sections.hpp"

namespace ztrack {
namespace sim {

bool set_rate(Scenario& s, double rate_hz, std::string& error) {
  if (!std::isfinite(rate_hz) || rate_hz < 1.0 || rate_hz > 10000.0) {
    error = "scenario: controller.rate_hz must be in [1, 10000]";
    return false;
  }
  s.rate_hz = rate_hz;
  s.app.period_us = static_cast<std::int64_t>(std::llround(1e6 / rate_hz));
  return true;
}

bool parse_scenario(const std::string& text, Scenario& out, std::string& error) {
  using config::JsonFields;
  using nlohmann::json;
  constexpr const char* kKind = "scenario";
  error.clear();
  json root;
  if (!config::parse_json_object(text, kKind, root, error)) return false;
  Scenario s;
  std::string err;
  JsonFields top(root, "", kKind, err);
  top.string("name", s.name, true);
  top.number("duration_s", s.duration_s, true, 0.0, 3600.0, true, "in (0, 3600]");

  // vehicle (limits shared with the ECU configuration; actuator lags are the plant's)
  if (const json* v = top.object("vehicle", true)) {
    JsonFields f = top.child(*v, "vehicle");
    auto& lim = s.app.vehicle;
    config::read_vehicle_limits(f, lim);
    f.number("tau_steer_s", s.plant.tau_steer_s, false, 0.0, 1.0, false, "in [0, 1]");
    f.number("tau_accel_s", s.plant.tau_accel_s, false, 0.0, 1.0, false, "in [0, 1]");
    f.number("delay_steer_s", s.plant.delay_steer_s, false, 0.0, 1.0, false, "in [0, 1]");
    f.number("delay_accel_s", s.plant.delay_accel_s, false, 0.0, 1.0, false, "in [0, 1]");
    s.plant.wheelbase_m = lim.wheelbase_m;
    s.plant.max_steer_rad = lim.max_steer_rad;
    s.plant.max_steer_rate_rad_s = lim.max_steer_rate_rad_s;
    s.plant.max_accel_m_s2 = lim.max_accel_m_s2;
  }

  // trajectory (the route)
  if (const json* t = top.object("trajectory", true)) {
    JsonFields f = top.child(*t, "trajectory");
    config::RouteSpec read = route_of(s);
    config::read_route(f, s.app.vehicle, read);
    s.waypoints = read.waypoints;
    s.planner = read.planner;
    s.leg_planners = read.leg_planners;
    s.speed_m_s = read.speed_m_s;
    s.kappa_max_per_m = read.kappa_max_per_m;
    s.sigma_max_per_m2 = read.sigma_max_per_m2;
    s.has_profile = read.has_profile;
    s.profile = read.profile;
  }

  // controller
  if (const json* c = top.object("controller", true)) {
    JsonFields f = top.child(*c, "controller");
    config::read_controller_law(f, s.app, true);
    double rate = 100.0;
    if (f.number("rate_hz", rate, true, 1.0, 10000.0, false, "in [1, 10000]")) set_rate(s, rate, err);
    config::check_actuator_model_fits(f, s.app);
    std::string scalar = "double";
    if (f.string("scalar", scalar, false)) {
      if (!parse_controller_scalar(scalar, s.scalar)) {
        f.fail(f.name("scalar") + " must be \"double\", \"float\" or \"fixed\" (got \"" + scalar + "\")");
      }
    }
    config::read_baseline_params(f, s.baselines);
  }

  // initial state
  if (const json* i = top.object("initial_state", true)) {
    JsonFields f = top.child(*i, "initial_state");
    f.number("x_m", s.initial.x_m, true, -1e6, 1e6, false, "in [-1e6, 1e6]");
    f.number("y_m", s.initial.y_m, true, -1e6, 1e6, false, "in [-1e6, 1e6]");
    f.number("psi_rad", s.initial.psi_rad, true, -100.0, 100.0, false, "in [-100, 100]");
    f.number("v_m_s", s.initial.v_m_s, true, 0.0, 50.0, false, "in [0, 50]");
    f.number("steer_rad", s.initial.steer_rad, false, -s.app.vehicle.max_steer_rad, s.app.vehicle.max_steer_rad,
             false, "within +-vehicle.max_steer_rad");
  }

  // noise (optional)
  if (const json* n = top.object("noise", false)) {
    JsonFields f = top.child(*n, "noise");
    f.number("pos_m", s.noise.pos_m, false, 0.0, 10.0, false, "in [0, 10]");
    f.number("psi_rad", s.noise.psi_rad, false, 0.0, 1.0, false, "in [0, 1]");
    f.number("v_m_s", s.noise.v_m_s, false, 0.0, 10.0, false, "in [0, 10]");
    f.number("steer_rad", s.noise.steer_rad, false, 0.0, 1.0, false, "in [0, 1]");
    double seed = 1;
    if (f.integer("seed", seed, false, 0.0, 9007199254740992.0, "an integer in [0, 2^53]")) {
      s.noise.seed = static_cast<std::uint64_t>(seed);
    }
  }

  // simulation (optional)
  if (const json* m = top.object("sim", false)) {
    JsonFields f = top.child(*m, "sim");
    double sub = 10;
    if (f.integer("substeps", sub, false, 1.0, 1000.0, "an integer in [1, 1000]")) {
      s.plant.substeps = static_cast<int>(sub);
    }
  }

  if (!err.empty()) {
    error = err;
    return false;
  }
  out = std::move(s);
  return true;
}

bool load_scenario(const std::string& path, Scenario& out, std::string& error) {
  std::string text;
  if (!config::read_text_file(path, "scenario", text, error)) return false;
  return parse_scenario(text, out, error);
}

config::RouteSpec route_of(const Scenario& s) {
  config::RouteSpec r;
  r.waypoints = s.waypoints;
  r.planner = s.planner;
  r.leg_planners = s.leg_planners;
  r.speed_m_s = s.speed_m_s;
  r.kappa_max_per_m = s.kappa_max_per_m;
  r.sigma_max_per_m2 = s.sigma_max_per_m2;
  r.has_profile = s.has_profile;
  r.profile = s.profile;
  return r;
}

}  // namespace sim
}  // namespace ztrack
