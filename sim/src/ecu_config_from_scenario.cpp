// Scenario <-> ECU configuration (see ecu_config_from_scenario.hpp).
#include "ztrack/sim/ecu_config_from_scenario.hpp"

#include <cmath>
#include <memory>
#include <sstream>

#include "ztrack/sim/reference_build.hpp"

namespace ztrack {
namespace sim {

bool ecu_config_from_scenario(const Scenario& s, const std::string& iface, config::EcuProgramConfig& out,
                              std::string& error) {
  auto ref = std::make_unique<SimTrajectory>();
  if (!build_reference(s, *ref, error)) return false;
  ReferenceDerivatives<double> r0;
  ref->evaluate(0.0, r0);
  const double offset_m = std::hypot(s.initial.x_m - r0.p_m.x(), s.initial.y_m - r0.p_m.y());
  config::EcuProgramConfig c;
  c.name = s.name;
  c.can_interface = iface;
  c.rate_hz = s.rate_hz;
  c.app = s.app;
  c.tracking_error_limit_m = std::ceil(std::fmax(2.0, 2.0 * offset_m + 2.0) * 10.0) / 10.0;
  c.route = route_of(s);
  c.tracking_s = s.duration_s;
  out = std::move(c);
  return true;
}

namespace {

/// Collects the first difference between an ECU config field and a scenario field.
class Compare {
 public:
  void num(const char* ecu_field, double e, const char* scenario_field, double sc) {
    if (!first_.empty() || e == sc) return;
    std::ostringstream m;
    m.precision(17);
    m << "ecu-config " << ecu_field << " = " << e << " differs from scenario " << scenario_field << " = " << sc;
    first_ = m.str();
  }
  void text(const char* ecu_field, const char* e, const char* scenario_field, const char* sc) {
    if (!first_.empty() || std::string(e) == sc) return;
    first_ = std::string("ecu-config ") + ecu_field + " = " + e + " differs from scenario " + scenario_field + " = " + sc;
  }
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

}  // namespace

std::string disagreement(const Scenario& s, const config::EcuProgramConfig& c) {
  Compare k;
  k.num("rates.control_hz", c.rate_hz, "controller.rate_hz", s.rate_hz);
  const auto& ev = c.app.vehicle;
  const auto& sv = s.app.vehicle;
  k.num("vehicle.wheelbase_m", ev.wheelbase_m, "vehicle.wheelbase_m", sv.wheelbase_m);
  k.num("vehicle.max_steer_rad", ev.max_steer_rad, "vehicle.max_steer_rad", sv.max_steer_rad);
  k.num("vehicle.max_steer_rate_rad_s", ev.max_steer_rate_rad_s, "vehicle.max_steer_rate_rad_s",
        sv.max_steer_rate_rad_s);
  k.num("vehicle.max_accel_m_s2", ev.max_accel_m_s2, "vehicle.max_accel_m_s2", sv.max_accel_m_s2);
  k.num("vehicle.brake_accel_m_s2", ev.brake_accel_m_s2, "vehicle.brake_accel_m_s2", sv.brake_accel_m_s2);
  k.num("vehicle.v_min_steer_m_s", ev.v_min_steer_m_s, "vehicle.v_min_steer_m_s", sv.v_min_steer_m_s);
  k.text("controller.type", app::to_string(c.app.controller), "controller.type", app::to_string(s.app.controller));
  k.text("controller.discretisation", app::to_string(c.app.discretisation), "controller.discretisation",
         app::to_string(s.app.discretisation));
  k.num("controller.eps_m", c.app.eps.eps_m, "controller.eps_m", s.app.eps.eps_m);
  k.num("controller.k_p", c.app.eps.k_p, "controller.k_p", s.app.eps.k_p);
  k.num("controller.k_d", c.app.eps.k_d, "controller.k_d", s.app.eps.k_d);
  k.num("controller.v_min_ref_m_s", c.app.eps.v_min_ref_m_s, "controller.v_min_ref_m_s", s.app.eps.v_min_ref_m_s);
  k.num("controller.actuator_model (present)", c.app.compensate_actuators ? 1.0 : 0.0,
        "controller.actuator_model (present)", s.app.compensate_actuators ? 1.0 : 0.0);
  k.num("controller.actuator_model.delay_steer_s", c.app.actuator.delay_steer_s,
        "controller.actuator_model.delay_steer_s", s.app.actuator.delay_steer_s);
  k.num("controller.actuator_model.tau_steer_s", c.app.actuator.tau_steer_s, "controller.actuator_model.tau_steer_s",
        s.app.actuator.tau_steer_s);
  k.num("controller.actuator_model.delay_accel_s", c.app.actuator.delay_accel_s,
        "controller.actuator_model.delay_accel_s", s.app.actuator.delay_accel_s);
  k.num("controller.actuator_model.tau_accel_s", c.app.actuator.tau_accel_s, "controller.actuator_model.tau_accel_s",
        s.app.actuator.tau_accel_s);
  k.num("route.waypoints (count)", static_cast<double>(c.route.waypoints.size()), "trajectory.waypoints (count)",
        static_cast<double>(s.waypoints.size()));
  for (std::size_t i = 0; k.first().empty() && i < s.waypoints.size(); ++i) {
    const auto& e = c.route.waypoints[i];
    const auto& w = s.waypoints[i];
    const std::string at = "[" + std::to_string(i) + "]";
    const std::string ef = "route.waypoints" + at, sf = "trajectory.waypoints" + at;
    k.num((ef + "[0]").c_str(), e.x_m, (sf + "[0]").c_str(), w.x_m);
    k.num((ef + "[1]").c_str(), e.y_m, (sf + "[1]").c_str(), w.y_m);
    k.num((ef + "[2]").c_str(), e.psi_rad, (sf + "[2]").c_str(), w.psi_rad);
  }
  k.text("route.planner", config::to_string(c.route.planner), "trajectory.planner", config::to_string(s.planner));
  for (std::size_t i = 0; k.first().empty() && i + 1 < s.waypoints.size(); ++i) {
    const std::string at = "[" + std::to_string(i) + "][3]";
    k.text(("route.waypoints" + at).c_str(), config::to_string(config::leg_planner(c.route, i)),
           ("trajectory.waypoints" + at).c_str(), config::to_string(config::leg_planner(route_of(s), i)));
  }
  k.num("route.speed_m_s", c.route.speed_m_s, "trajectory.speed_m_s", s.speed_m_s);
  k.num("route.kappa_max_per_m", c.route.kappa_max_per_m, "trajectory.kappa_max_per_m", s.kappa_max_per_m);
  k.num("route.sigma_max_per_m2", c.route.sigma_max_per_m2, "trajectory.sigma_max_per_m2", s.sigma_max_per_m2);
  k.num("route.tracking_s", c.tracking_s, "duration_s", s.duration_s);
  return k.first();
}

}  // namespace sim
}  // namespace ztrack
