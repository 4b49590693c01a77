// libFuzzer target: the scenario parser (sim/src/scenario.cpp, parse_scenario) on arbitrary text.
// Properties on every input:
//  * accepted: every field inside its documented range (docs/scenario-parameters.md, re-checked
//    here), the period is round(1e6 / rate_hz), the plant accepts its parameters and the
//    product controller its own (for zero_error_eps / plain_eps);
//  * rejected: the message names a known field (config_check.hpp) or is one of the two
//    documented document-level forms.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "config_check.hpp"
#include "ztrack/app/tracking_controller_instances.hpp"
#include "ztrack/sim/plant.hpp"
#include "ztrack/sim/scenario.hpp"

using ztrack::Status;
using ztrack_fuzz::in_range;

namespace {

const char* const kFields[] = {
    "name", "duration_s", "vehicle", "vehicle.wheelbase_m", "vehicle.max_steer_rad", "vehicle.max_steer_rate_rad_s",
    "vehicle.max_accel_m_s2", "vehicle.brake_accel_m_s2", "vehicle.v_min_steer_m_s", "vehicle.tau_steer_s",
    "vehicle.tau_accel_s", "vehicle.delay_steer_s", "vehicle.delay_accel_s", "controller.actuator_model", "controller.actuator_model.delay_steer_s", "controller.actuator_model.tau_steer_s", "controller.actuator_model.delay_accel_s", "controller.actuator_model.tau_accel_s", "trajectory", "trajectory.waypoints", "trajectory.speed_m_s", "trajectory.kappa_max_per_m",
    "trajectory.sigma_max_per_m2", "trajectory.planner", "trajectory.profile", "trajectory.profile.v_start_m_s",
    "trajectory.profile.accel_max_m_s2", "trajectory.profile.decel_max_m_s2", "trajectory.profile.jerk_max_m_s3",
    "trajectory.profile.lat_accel_max_m_s2", "trajectory.profile.stop_at_end", "trajectory.profile.cusp_dwell_s",
    "controller", "controller.type", "controller.eps_m", "controller.k_p",
    "controller.k_d", "controller.v_min_ref_m_s", "controller.discretisation", "controller.rate_hz",
    "controller.scalar", "controller.pure_pursuit", "controller.pure_pursuit.k_lookahead_s",
    "controller.pure_pursuit.l_min_m", "controller.stanley", "controller.stanley.k_gain",
    "controller.stanley.k_soft_m_s", "controller.speed_loop", "controller.speed_loop.k_v_per_s",
    "controller.speed_loop.k_s_per_s", "initial_state", "initial_state.x_m", "initial_state.y_m",
    "initial_state.psi_rad", "initial_state.v_m_s", "initial_state.steer_rad", "noise", "noise.pos_m",
    "noise.psi_rad", "noise.v_m_s", "noise.steer_rad", "noise.seed", "sim", "sim.substeps", nullptr};

void check_accepted(const ztrack::sim::Scenario& s) {
  ZT_FUZZ_CHECK(in_range(s.duration_s, 0, 3600, true), "duration_s %g", s.duration_s);
  const auto& v = s.app.vehicle;
  ZT_FUZZ_CHECK(in_range(v.wheelbase_m, 0, 20, true) && in_range(v.max_steer_rad, 0, 1.2, true) &&
                    in_range(v.max_steer_rate_rad_s, 0, 20, true) && in_range(v.max_accel_m_s2, 0, 20, true) &&
                    in_range(v.brake_accel_m_s2, 0, v.max_accel_m_s2, true) && in_range(v.v_min_steer_m_s, 0, 5, true),
                "vehicle limits");
  ZT_FUZZ_CHECK(in_range(s.plant.tau_steer_s, 0, 1) && in_range(s.plant.tau_accel_s, 0, 1), "actuator lags");
  ZT_FUZZ_CHECK(s.plant.wheelbase_m == v.wheelbase_m && s.plant.max_steer_rad == v.max_steer_rad &&
                    s.plant.max_steer_rate_rad_s == v.max_steer_rate_rad_s && s.plant.max_accel_m_s2 == v.max_accel_m_s2,
                "plant limits differ from the vehicle's");
  ZT_FUZZ_CHECK(s.waypoints.size() >= 2 && s.waypoints.size() <= 16, "%zu waypoints", s.waypoints.size());
  for (const auto& w : s.waypoints) {
    ZT_FUZZ_CHECK(std::isfinite(w.x_m) && std::isfinite(w.y_m) && std::isfinite(w.psi_rad), "waypoint not finite");
  }
  ZT_FUZZ_CHECK(in_range(s.speed_m_s, 0, 50, true) && in_range(s.kappa_max_per_m, 0, 10, true) &&
                    in_range(s.sigma_max_per_m2, 0, 10, true) &&
                    s.kappa_max_per_m <= std::tan(v.max_steer_rad) / v.wheelbase_m,
                "route limits");
  ZT_FUZZ_CHECK(in_range(s.rate_hz, 1, 10000) && s.app.period_us == std::llround(1e6 / s.rate_hz), "rate %g period %lld",
                s.rate_hz, static_cast<long long>(s.app.period_us));
  const auto& e = s.app.eps;
  ZT_FUZZ_CHECK(in_range(e.eps_m, 0, 50, true) && in_range(e.k_p, 0, 1e4, true) && in_range(e.k_d, 0, 1e4, true) &&
                    in_range(e.v_min_ref_m_s, 0, 10),
                "eps gains");
  const auto& b = s.baselines;
  ZT_FUZZ_CHECK(in_range(b.pure_pursuit.k_lookahead_s, 0, 10) && in_range(b.pure_pursuit.l_min_m, 0, 100, true) &&
                    in_range(b.stanley.k_gain, 0, 100, true) && in_range(b.stanley.k_soft_m_s, 0, 100, true) &&
                    in_range(b.speed.k_v_per_s, 0, 100) && in_range(b.speed.k_s_per_s, 0, 100),
                "baseline gains");
  const auto& i = s.initial;
  ZT_FUZZ_CHECK(in_range(i.x_m, -1e6, 1e6) && in_range(i.y_m, -1e6, 1e6) && in_range(i.psi_rad, -100, 100) &&
                    in_range(i.v_m_s, 0, 50) && in_range(i.steer_rad, -v.max_steer_rad, v.max_steer_rad),
                "initial state");
  const auto& n = s.noise;
  ZT_FUZZ_CHECK(in_range(n.pos_m, 0, 10) && in_range(n.psi_rad, 0, 1) && in_range(n.v_m_s, 0, 10) &&
                    in_range(n.steer_rad, 0, 1) && n.seed <= (std::uint64_t{1} << 53),
                "noise");
  ZT_FUZZ_CHECK(s.plant.substeps >= 1 && s.plant.substeps <= 1000, "substeps %d", s.plant.substeps);

  // Usable: the plant takes its parameters, the product controller its own.
  ztrack::sim::Plant plant;
  ZT_FUZZ_CHECK(plant.configure(s.plant), "accepted scenario refused by the plant");
  if (s.app.controller == ztrack::app::ControllerType::ZeroErrorEps ||
      s.app.controller == ztrack::app::ControllerType::PlainEps) {
    auto ctl = std::make_unique<ztrack::app::HostTrackingController<double>>();
    const Status st = ctl->configure(s.app);
    ZT_FUZZ_CHECK(st == Status::Ok, "accepted scenario refused by the controller: %s", ztrack::to_string(st));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ztrack::sim::Scenario s;
  std::string err;
  if (ztrack::sim::parse_scenario(text, s, err)) {
    ZT_FUZZ_CHECK(err.empty(), "accepted with a message: %s", err.c_str());
    check_accepted(s);
  } else {
    ztrack_fuzz::check_rejection(err, "scenario", kFields);
  }
  return 0;
}
