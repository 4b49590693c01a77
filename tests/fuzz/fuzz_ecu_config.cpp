// libFuzzer target: the ECU configuration parser (platform/linux/config, parse_ecu_config) on
// arbitrary text. Properties on every input:
//  * accepted: every field inside its documented range (docs/ecu-config.md, re-checked here), the
//    period is round(1e6 / rate), and the configuration is usable: the controller and the ECU
//    application accept what it derives (app::TrackingController::configure,
//    ecu::EcuApp::configure of ecu_app_config) and to_json_text reads back to the same values;
//  * rejected: the message names a known field (config_check.hpp) or is one of the two
//    documented document-level forms.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "config_check.hpp"
#include "ztrack/app/tracking_controller_instances.hpp"
#include "ztrack/config/ecu_config.hpp"
#include "ztrack/ecu/ecu_app_instances.hpp"

using ztrack::Status;
using ztrack_fuzz::in_range;

namespace {

const char* const kFields[] = {"name", "can", "can.interface", "rates", "rates.control_hz",
                               "rates.status_every_n_steps", "vehicle", "vehicle.wheelbase_m",
                               "vehicle.max_steer_rad", "vehicle.max_steer_rate_rad_s", "vehicle.max_accel_m_s2",
                               "vehicle.brake_accel_m_s2", "vehicle.v_min_steer_m_s", "controller", "controller.type",
                               "controller.eps_m", "controller.k_p", "controller.k_d", "controller.v_min_ref_m_s",
                               "controller.discretisation", "controller.actuator_model", "controller.actuator_model.delay_steer_s", "controller.actuator_model.tau_steer_s", "controller.actuator_model.delay_accel_s", "controller.actuator_model.tau_accel_s", "actuators", "actuators.max_jerk_m_s3", "supervisor",
                               "supervisor.tracking_error_limit_m", "supervisor.standstill_speed_m_s",
                               "supervisor.max_outside_region_steps", "supervisor.max_consecutive_counter_errors",
                               "supervisor.resync_frames", "supervisor.max_step_gap_periods",
                               "supervisor.pose_jump_max_m", "supervisor.pose_jump_max_rad", "timeouts", "timeouts.safe_stop_margin_s",
                               "timeouts.shutdown_s", "route", "route.source", "route.waypoints", "route.speed_m_s",
                               "route.kappa_max_per_m", "route.sigma_max_per_m2", "route.tracking_s", nullptr};

void check_accepted(const ztrack::config::EcuProgramConfig& c) {
  ZT_FUZZ_CHECK(c.can_interface.size() < 16, "can.interface of %zu characters", c.can_interface.size());
  ZT_FUZZ_CHECK(in_range(c.rate_hz, 10, 10000), "rates.control_hz %g", c.rate_hz);
  ZT_FUZZ_CHECK(c.app.period_us == std::llround(1e6 / c.rate_hz), "period %lld us at %g Hz",
                static_cast<long long>(c.app.period_us), c.rate_hz);
  ZT_FUZZ_CHECK(c.status_every_n_steps >= 1 && c.status_every_n_steps <= 1000, "status_every_n_steps %u",
                c.status_every_n_steps);
  const auto& v = c.app.vehicle;
  ZT_FUZZ_CHECK(in_range(v.wheelbase_m, 0, 20, true), "wheelbase_m %g", v.wheelbase_m);
  ZT_FUZZ_CHECK(in_range(v.max_steer_rad, 0, 1.2, true), "max_steer_rad %g", v.max_steer_rad);
  ZT_FUZZ_CHECK(in_range(v.max_steer_rate_rad_s, 0, 20, true), "max_steer_rate_rad_s %g", v.max_steer_rate_rad_s);
  ZT_FUZZ_CHECK(in_range(v.max_accel_m_s2, 0, 20, true), "max_accel_m_s2 %g", v.max_accel_m_s2);
  ZT_FUZZ_CHECK(in_range(v.brake_accel_m_s2, 0, v.max_accel_m_s2, true), "brake_accel_m_s2 %g", v.brake_accel_m_s2);
  ZT_FUZZ_CHECK(in_range(v.v_min_steer_m_s, 0, 5, true), "v_min_steer_m_s %g", v.v_min_steer_m_s);
  ZT_FUZZ_CHECK(c.app.controller == ztrack::app::ControllerType::ZeroErrorEps ||
                    c.app.controller == ztrack::app::ControllerType::PlainEps,
                "not the product controller");
  const auto& e = c.app.eps;
  ZT_FUZZ_CHECK(in_range(e.eps_m, 0, 50, true) && in_range(e.k_p, 0, 1e4, true) && in_range(e.k_d, 0, 1e4, true) &&
                    in_range(e.v_min_ref_m_s, 0, 10),
                "gains eps %g k_p %g k_d %g v_min_ref %g", e.eps_m, e.k_p, e.k_d, e.v_min_ref_m_s);
  ZT_FUZZ_CHECK(in_range(c.max_jerk_m_s3, 0, 1000, true), "max_jerk_m_s3 %g", c.max_jerk_m_s3);
  ZT_FUZZ_CHECK(in_range(c.tracking_error_limit_m, 0, 1000, true), "tracking_error_limit_m %g", c.tracking_error_limit_m);
  ZT_FUZZ_CHECK(in_range(c.standstill_speed_m_s, 0, 5, true), "standstill_speed_m_s %g", c.standstill_speed_m_s);
  ZT_FUZZ_CHECK(c.max_consecutive_counter_errors <= 15 && c.resync_frames >= 1 && c.resync_frames <= 15,
                "counter errors %u resync %u", c.max_consecutive_counter_errors, c.resync_frames);
  ZT_FUZZ_CHECK(c.max_step_gap_periods >= 2 && c.max_step_gap_periods <= 1000, "max_step_gap_periods %u",
                c.max_step_gap_periods);
  ZT_FUZZ_CHECK(in_range(c.pose_jump_max_m, 0, 100, true) && in_range(c.pose_jump_max_rad, 0, 3.2, true),
                "pose_jump_max %g m %g rad", c.pose_jump_max_m, c.pose_jump_max_rad);
  ZT_FUZZ_CHECK(c.safe_stop_margin_us > 0 && c.safe_stop_margin_us <= 60000000, "safe_stop_margin %lld us",
                static_cast<long long>(c.safe_stop_margin_us));
  ZT_FUZZ_CHECK(c.shutdown_max_us > 0 && c.shutdown_max_us <= 600000000, "shutdown %lld us",
                static_cast<long long>(c.shutdown_max_us));
  const auto& r = c.route;
  ZT_FUZZ_CHECK(r.waypoints.size() >= 2 && r.waypoints.size() <= 16, "%zu waypoints", r.waypoints.size());
  for (const auto& w : r.waypoints) {
    ZT_FUZZ_CHECK(std::isfinite(w.x_m) && std::isfinite(w.y_m) && std::isfinite(w.psi_rad), "waypoint not finite");
  }
  ZT_FUZZ_CHECK(in_range(r.speed_m_s, 0, 50, true) && in_range(r.kappa_max_per_m, 0, 10, true) &&
                    in_range(r.sigma_max_per_m2, 0, 10, true),
                "route limits v %g kappa %g sigma %g", r.speed_m_s, r.kappa_max_per_m, r.sigma_max_per_m2);
  ZT_FUZZ_CHECK(r.kappa_max_per_m <= std::tan(v.max_steer_rad) / v.wheelbase_m, "kappa_max %g beyond the steering",
                r.kappa_max_per_m);
  ZT_FUZZ_CHECK(in_range(c.tracking_s, 0, 3600, true), "tracking_s %g", c.tracking_s);

  // Usable: what the configuration derives is accepted by its consumers.
  auto ctl = std::make_unique<ztrack::app::HostTrackingController<double>>();
  const Status sc = ctl->configure(c.app);
  ZT_FUZZ_CHECK(sc == Status::Ok, "accepted configuration refused by the controller: %s", ztrack::to_string(sc));
  ztrack::ecu::HostEcuApp<double> app(*ctl);
  const Status se = app.configure(ztrack::config::ecu_app_config(c));
  ZT_FUZZ_CHECK(se == Status::Ok, "accepted configuration refused by the ECU application: %s", ztrack::to_string(se));

  // Round trip through the file format.
  ztrack::config::EcuProgramConfig back;
  std::string err;
  ZT_FUZZ_CHECK(ztrack::config::parse_ecu_config(ztrack::config::to_json_text(c), back, err),
                "to_json_text does not read back: %s", err.c_str());
  ZT_FUZZ_CHECK(back.rate_hz == c.rate_hz && back.app.period_us == c.app.period_us &&
                    back.safe_stop_margin_us == c.safe_stop_margin_us && back.shutdown_max_us == c.shutdown_max_us &&
                    back.route.waypoints.size() == c.route.waypoints.size() && back.tracking_s == c.tracking_s &&
                    back.app.vehicle.brake_accel_m_s2 == c.app.vehicle.brake_accel_m_s2,
                "to_json_text reads back different values");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ztrack::config::EcuProgramConfig c;
  std::string err;
  if (ztrack::config::parse_ecu_config(text, c, err)) {
    ZT_FUZZ_CHECK(err.empty(), "accepted with a message: %s", err.c_str());
    check_accepted(c);
  } else {
    ztrack_fuzz::check_rejection(err, "ecu-config", kFields);
  }
  return 0;
}
