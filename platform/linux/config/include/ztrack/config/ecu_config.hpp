// The ECU program's configuration file (JSON, docs/ecu-config.md): vehicle limits,
// controller and gains, CAN interface, rates, supervisor limits, timeouts and the route
// source (waypoints and CC limits in the file until routes arrive over CAN). Host code,
// read by ztrack-ecu and by the simulator (ztrack-sim sitl, ztrack-sim ecu-config).
// Invalid files are refused with a message naming the field, e.g.
// "ecu-config: route.speed_m_s must be > 0 (and <= 50)".
#pragma once

#include <cstdint>
#include <string>

#include "ztrack/app/control_types.hpp"
#include "ztrack/config/route.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/ecu/route_plan.hpp"

namespace ztrack {
namespace config {

/// Where the ECU's route comes from. Only "config" (the file's own route) exists today.
enum class RouteSource : std::uint8_t { Config };

/// Routes over CAN (section `routes`, docs/ecu-config.md, docs/routes.md): the kernel's
/// CAN_ISOTP socket on ROUTE_REQUEST 0x6A0 / ROUTE_FLOW_CONTROL 0x6A8, the AES-128-CMAC key
/// file and the persisted route counter, and the planning thresholds.
struct RoutesConfig {
  bool enabled{false};                 ///< routes.enabled: accept routes over CAN
  std::string key_file;                ///< routes.key_file: 32 hex digits, mode 0600 (load_key_file)
  std::string counter_file;            ///< routes.counter_file: the freshness record (FileCounterStore)
  std::uint8_t block_size{0};          ///< routes.isotp_block_size: BS of the ECU's flow control
  std::int64_t stmin_us{0};            ///< routes.isotp_stmin_us: STmin asked of the planner
  ecu::RoutePlanConfig<double> plan{}; ///< routes.engage_from_anywhere, .on_start_max_m, .on_start_max_rad, .join_lead_s, .join_lead_min_m
};

/// One ECU configuration, everything validated.
struct EcuProgramConfig {
  std::string name;
  std::string can_interface;               ///< can.interface; "" if absent (then --can must name it)
  double rate_hz{100.0};                   ///< rates.control_hz; app.period_us = round(1e6 / rate_hz)
  std::uint32_t status_every_n_steps{1};   ///< rates.status_every_n_steps (CONTROLLER_STATUS period in steps)
  app::ControllerParams<double> app{};     ///< product controller (zero_error_eps or plain_eps), gains, vehicle limits, period
  double max_jerk_m_s3{10.0};              ///< actuators.max_jerk_m_s3
  double tracking_error_limit_m{2.0};      ///< supervisor.tracking_error_limit_m
  double standstill_speed_m_s{0.05};       ///< supervisor.standstill_speed_m_s
  std::uint16_t max_outside_region_steps{100};       ///< supervisor.max_outside_region_steps
  std::uint8_t max_consecutive_counter_errors{3};    ///< supervisor.max_consecutive_counter_errors
  std::uint8_t resync_frames{2};                     ///< supervisor.resync_frames
  std::uint32_t max_step_gap_periods{5};   ///< supervisor.max_step_gap_periods: STEP_DEADLINE_MISSED above this
  double pose_jump_max_m{0.5};             ///< supervisor.pose_jump_max_m: POSE_JUMP position deviation
  double pose_jump_max_rad{0.1};           ///< supervisor.pose_jump_max_rad: POSE_JUMP heading deviation
  std::int64_t safe_stop_margin_us{2000000};  ///< timeouts.safe_stop_margin_s
  std::int64_t shutdown_max_us{5000000};      ///< timeouts.shutdown_s: longest wait for standstill at exit
  RouteSource route_source{RouteSource::Config};  ///< route.source
  RouteSpec route{};                          ///< route.{waypoints, speed_m_s, kappa_max_per_m, sigma_max_per_m2}
  double tracking_s{60.0};                    ///< route.tracking_s: TRAJECTORY_COMPLETE this long after engagement
  bool has_start_route{true};                 ///< route.waypoints given (optional with routes.enabled: the ECU waits in INIT)
  RoutesConfig routes{};                      ///< routes.*
};

/// Parses and validates an ECU configuration from JSON text; false with a message naming
/// the field ("ecu-config: rates.control_hz must be in [1, 10000]").
bool parse_ecu_config(const std::string& json_text, EcuProgramConfig& out, std::string& error);

/// Reads and parses a configuration file (also fails on an unreadable file).
bool load_ecu_config(const std::string& path, EcuProgramConfig& out, std::string& error);

/// Sets the control rate and period_us = round(1e6 / rate_hz); false with a message if
/// outside [kMinControlHz, kMaxControlHz] = [10, 10000] Hz.
bool set_ecu_rate(EcuProgramConfig& c, double rate_hz, std::string& error);

/// Lowest control rate of the ECU (Hz): the one whose period is EcuApp's longest.
constexpr double kMinControlHz = 1e6 / static_cast<double>(ecu::kMaxPeriodUs);
/// Highest control rate of the ECU (Hz).
constexpr double kMaxControlHz = 10000.0;
static_assert(kMinControlHz == 10.0 && kMaxControlHz == 10000.0,
              "the messages say [10, 10000] (ecu_config.cpp, ztrack-ecu and ztrack-replay --rate)");

/// The configuration as JSON text in the file format (parse_ecu_config reads it back equal).
std::string to_json_text(const EcuProgramConfig& c);

/// The ECU application's parameters: period, actuator limits = the vehicle's limits
/// inside the DBC ranges of STEERING_CMD.STEER_ANGLE_CMD / STEER_RATE_CMD and
/// ACCEL_CMD.ACCEL_REQ (messages_generated.hpp), safe-stop deceleration = the vehicle's
/// brake deceleration, supervisor limits and timeouts of the file.
ecu::EcuConfig<double> ecu_app_config(const EcuProgramConfig& c);

}  // namespace config
}  // namespace ztrack
