// Shared JSON sections of scenarios and ECU configurations (see sections.hpp).
#include "ztrack/config/sections.hpp"

#include "ztrack/app/actuator_compensation.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace ztrack {
namespace config {

void read_vehicle_limits(JsonFields& f, app::VehicleLimits<double>& out) {
  double L = 2.5, steer = 0.6, rate = 2.0, acc = 4.0;
  f.number("wheelbase_m", L, true, 0.0, 20.0, true, "in (0, 20]");
  f.number("max_steer_rad", steer, true, 0.0, 1.2, true, "in (0, 1.2]");
  f.number("max_steer_rate_rad_s", rate, true, 0.0, 20.0, true, "in (0, 20]");
  f.number("max_accel_m_s2", acc, true, 0.0, 20.0, true, "in (0, 20]");
  double brake = 0.5 * acc;
  f.number("brake_accel_m_s2", brake, false, 0.0, acc, true, "in (0, max_accel_m_s2]");
  double vmin = 0.1;
  f.number("v_min_steer_m_s", vmin, false, 0.0, 5.0, true, "in (0, 5]");
  out.wheelbase_m = L;
  out.max_steer_rad = steer;
  out.max_steer_rate_rad_s = rate;
  out.max_accel_m_s2 = acc;
  out.brake_accel_m_s2 = brake;
  out.v_min_steer_m_s = vmin;
}

void read_controller_law(JsonFields& f, app::ControllerParams<double>& app, bool allow_baselines) {
  std::string type;
  if (f.string("type", type, true)) {
    const bool known = app::parse_controller_type(type.c_str(), app.controller);
    const bool product = app.controller == app::ControllerType::ZeroErrorEps || app.controller == app::ControllerType::PlainEps;
    if (!known) {
      f.fail(f.name("type") + (allow_baselines ? " must be one of zero_error_eps, plain_eps, pure_pursuit, stanley (got \""
                                               : " must be zero_error_eps or plain_eps (got \"") +
             type + "\")");
    } else if (!allow_baselines && !product) {
      f.fail(f.name("type") + " must be zero_error_eps or plain_eps: the ECU ships the product controller only (got \"" +
             type + "\")");
    }
  }
  f.number("eps_m", app.eps.eps_m, false, 0.0, 50.0, true, "> 0 (and <= 50)");
  f.number("k_p", app.eps.k_p, false, 0.0, 1e4, true, "> 0");
  f.number("k_d", app.eps.k_d, false, 0.0, 1e4, true, "> 0");
  f.number("v_min_ref_m_s", app.eps.v_min_ref_m_s, false, 0.0, 10.0, false, "in [0, 10]");
  std::string disc = "midpoint";
  if (f.string("discretisation", disc, false) && !app::parse_discretisation(disc.c_str(), app.discretisation)) {
    f.fail(f.name("discretisation") + " must be \"zoh\" or \"midpoint\" (got \"" + disc + "\")");
  }
  // The actuator model the product compensates (docs/actuator-dynamics.md); absent: none.
  if (const nlohmann::json* am = f.has("actuator_model") ? f.object("actuator_model", true) : nullptr) {
    JsonFields g = f.child(*am, "actuator_model");
    app::ActuatorModel<double>& m = app.actuator;
    g.number("delay_steer_s", m.delay_steer_s, false, 0.0, 1.0, false, "in [0, 1]");
    g.number("tau_steer_s", m.tau_steer_s, false, 0.0, 1.0, false, "in [0, 1]");
    g.number("delay_accel_s", m.delay_accel_s, false, 0.0, 1.0, false, "in [0, 1]");
    g.number("tau_accel_s", m.tau_accel_s, false, 0.0, 1.0, false, "in [0, 1]");
    app.compensate_actuators = g.ok();
  }
}

void check_actuator_model_fits(JsonFields& f, const app::ControllerParams<double>& app) {
  if (!f.ok() || !app.compensate_actuators) return;
  const double d = std::fmax(app.actuator.delay_steer_s, app.actuator.delay_accel_s);
  const double T = static_cast<double>(app.period_us) * 1e-6;
  const double periods = static_cast<double>(app::kActuatorHistoryCapacity) - 3.0;
  if (d / T + 3.0 > static_cast<double>(app::kActuatorHistoryCapacity)) {
    // Named by the longer of the two dead times (the form "<field> must ..." of every rejection).
    const char* field = app.actuator.delay_steer_s >= app.actuator.delay_accel_s ? "actuator_model.delay_steer_s"
                                                                                 : "actuator_model.delay_accel_s";
    f.fail(f.name(field) + " must be at most " + std::to_string(static_cast<int>(periods)) +
           " control periods (" + std::to_string(periods * T) + " s at this rate): the command history's capacity");
  }
}

void read_baseline_params(JsonFields& f, eval::BaselineParams<double>& b) {
  if (const nlohmann::json* pp = f.object("pure_pursuit", false)) {
    JsonFields g = f.child(*pp, "pure_pursuit");
    g.number("k_lookahead_s", b.pure_pursuit.k_lookahead_s, false, 0.0, 10.0, false, "in [0, 10]");
    g.number("l_min_m", b.pure_pursuit.l_min_m, false, 0.0, 100.0, true, "in (0, 100]");
  }
  if (const nlohmann::json* st = f.object("stanley", false)) {
    JsonFields g = f.child(*st, "stanley");
    g.number("k_gain", b.stanley.k_gain, false, 0.0, 100.0, true, "in (0, 100]");
    g.number("k_soft_m_s", b.stanley.k_soft_m_s, false, 0.0, 100.0, true, "in (0, 100]");
  }
  if (const nlohmann::json* sp = f.object("speed_loop", false)) {
    JsonFields g = f.child(*sp, "speed_loop");
    g.number("k_v_per_s", b.speed.k_v_per_s, false, 0.0, 100.0, false, "in [0, 100]");
    g.number("k_s_per_s", b.speed.k_s_per_s, false, 0.0, 100.0, false, "in [0, 100]");
  }
}

void read_route(JsonFields& f, const app::VehicleLimits<double>& vehicle, RouteSpec& out) {
  // The planner of every leg (exact words; absent: CC-Dubins), docs/reverse-and-cusps.md.
  std::string planner = to_string(out.planner);
  if (f.string("planner", planner, false) && !parse_route_planner(planner, out.planner)) {
    f.fail(f.name("planner") + " must be \"cc_dubins\" or \"cc_reeds_shepp\" (got \"" + planner + "\")");
  }
  if (f.ok()) {
    if (!f.has("waypoints")) {
      f.fail(f.name("waypoints") + " is missing");
    } else if (!f.at("waypoints").is_array()) {
      f.fail(f.name("waypoints") + " must be an array of [x_m, y_m, psi_rad]");
    } else if (f.at("waypoints").size() < 2) {
      f.fail(f.name("waypoints") + " must have at least 2 waypoints");
    } else if (f.at("waypoints").size() > kMaxWaypoints) {
      f.fail(f.name("waypoints") + " must have at most " + std::to_string(kMaxWaypoints) + " waypoints");
    } else {
      std::size_t i = 0;
      const std::size_t n = f.at("waypoints").size();
      std::vector<RoutePlanner> legs;
      bool any_leg = false;
      for (const nlohmann::json& w : f.at("waypoints")) {
        bool good = w.is_array() && (w.size() == 3 || w.size() == 4);
        for (std::size_t k = 0; good && k < 3; ++k) good = w[k].is_number() && std::isfinite(w[k].get<double>());
        if (!good) {
          f.fail(f.name("waypoints") + "[" + std::to_string(i) + "] must be [x_m, y_m, psi_rad] (3 finite numbers)");
          break;
        }
        // The optional 4th element: the planner of the leg from this waypoint to the next.
        RoutePlanner leg = out.planner;  // legs without their own take the route's planner
        if (w.size() == 4) {
          const std::string at = f.name("waypoints") + "[" + std::to_string(i) + "][3]";
          if (!w[3].is_string() || !parse_route_planner(w[3].get<std::string>(), leg)) {
            f.fail(at + " must be \"cc_dubins\" or \"cc_reeds_shepp\" (the planner of the leg to the next waypoint)");
            break;
          }
          if (i + 1 == n) {
            f.fail(at + ": the last waypoint starts no leg");
            break;
          }
          any_leg = true;
        }
        legs.push_back(leg);
        out.waypoints.push_back(Pose2<double>{w[0].get<double>(), w[1].get<double>(), w[2].get<double>()});
        ++i;
      }
      if (any_leg && f.ok()) out.leg_planners.assign(legs.begin(), legs.begin() + static_cast<long>(n - 1));
    }
  }
  f.number("speed_m_s", out.speed_m_s, true, 0.0, 50.0, true, "> 0 (and <= 50)");
  f.number("kappa_max_per_m", out.kappa_max_per_m, true, 0.0, 10.0, true, "in (0, 10]");
  f.number("sigma_max_per_m2", out.sigma_max_per_m2, true, 0.0, 10.0, true, "in (0, 10]");
  if (f.ok() && std::tan(vehicle.max_steer_rad) / vehicle.wheelbase_m < out.kappa_max_per_m) {
    f.fail(f.name("kappa_max_per_m") + " must be <= tan(vehicle.max_steer_rad) / vehicle.wheelbase_m");
  }
  // The optional speed profile (docs/speed-profile.md); absent: constant speed.
  if (f.ok() && f.has("profile")) {
    if (const nlohmann::json* p = f.object("profile", true)) {
      JsonFields g = f.child(*p, "profile");
      trajectory::ProfileLimits<double>& pr = out.profile;
      pr.speed_m_s = out.speed_m_s;
      g.number("v_start_m_s", pr.v_start_m_s, true, 0.0, out.speed_m_s, false, "in [0, speed_m_s]");
      g.boolean("stop_at_end", pr.stop_at_end, true);
      g.number("accel_max_m_s2", pr.accel_max_m_s2, true, 0.0, 20.0, true, "in (0, 20]");
      g.number("decel_max_m_s2", pr.decel_max_m_s2, true, 0.0, 20.0, true, "in (0, 20]");
      g.number("jerk_max_m_s3", pr.jerk_max_m_s3, true, 0.0, 20.0, true, "in (0, 20]");
      g.number("lat_accel_max_m_s2", pr.lat_accel_max_m_s2, true, 0.0, 20.0, true, "in (0, 20]");
      g.number("cusp_dwell_s", pr.cusp_dwell_s, false, 0.0, 60.0, false, "in [0, 60]");
      out.has_profile = g.ok();
    }
  }
  // Reverse legs need the speed profile: only it stops at a cusp (a constant speed cannot).
  bool any_rs = false;
  for (std::size_t i = 0; i + 1 < out.waypoints.size(); ++i) any_rs = any_rs || leg_planner(out, i) == RoutePlanner::CcReedsShepp;
  if (f.ok() && any_rs && !out.has_profile) {
    f.fail(f.name("planner") + " \"cc_reeds_shepp\" needs " + f.name("profile") +
           " (the speed profile stops at every cusp; a constant speed cannot)");
  }
}

}  // namespace config
}  // namespace ztrack
