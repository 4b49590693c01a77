// The ECU configuration file (platform/linux/config): the shipped paper configuration
// loads, every field has a message naming it when it is wrong, the JSON writer reads
// back equal, the ECU application's command limits come from the DBC's signal ranges
// (messages_generated.hpp), and the route planning names the stage that failed.
#include <cmath>
#include <memory>
#include <string>

#include "ztrack/can/messages.hpp"
#include "ztrack/config/ecu_config.hpp"
#include "ztrack/config/route.hpp"

// last: its memory-leak macros must not see the standard headers
#include "CppUTest/TestHarness.h"

using namespace ztrack;
using config::EcuProgramConfig;

namespace {

const std::string kPaper = std::string(ZTRACK_SOURCE_DIR) + "/config/ecu/paper.json";

const char* const kMinimal = R"({
  "name": "t",
  "rates": {"control_hz": 50},
  "vehicle": {"wheelbase_m": 2.5, "max_steer_rad": 0.6, "max_steer_rate_rad_s": 2.0, "max_accel_m_s2": 4.0},
  "controller": {"type": "zero_error_eps"},
  "route": {"waypoints": [[0, 0, 0], [20, 0, 0]], "speed_m_s": 3, "kappa_max_per_m": 0.2,
            "sigma_max_per_m2": 0.05, "tracking_s": 10}
})";

/// The message parse_ecu_config gives for kMinimal with `from` replaced by `to`.
std::string error_for(const std::string& from, const std::string& to) {
  std::string text = kMinimal;
  const std::size_t at = text.find(from);
  CHECK_TEXT(at != std::string::npos, from.c_str());
  text.replace(at, from.size(), to);
  EcuProgramConfig c;
  std::string err;
  CHECK_FALSE_TEXT(config::parse_ecu_config(text, c, err), to.c_str());
  return err;
}

}  // namespace

TEST_GROUP(EcuConfigFile){};

TEST(EcuConfigFile, ShippedPaperConfigLoads) {
  EcuProgramConfig c;
  std::string err;
  CHECK_TEXT(config::load_ecu_config(kPaper, c, err), err.c_str());
  STRCMP_EQUAL("paper", c.name.c_str());
  STRCMP_EQUAL("vcan0", c.can_interface.c_str());
  CHECK_EQUAL(10000, c.app.period_us);
  CHECK(c.app.controller == app::ControllerType::ZeroErrorEps);
  DOUBLES_EQUAL(5.0, c.app.eps.eps_m, 0.0);
  CHECK_EQUAL(3U, c.route.waypoints.size());
  DOUBLES_EQUAL(3.92699, c.route.waypoints[1].psi_rad, 0.0);
  DOUBLES_EQUAL(60.0, c.tracking_s, 0.0);
  DOUBLES_EQUAL(20.9, c.tracking_error_limit_m, 0.0);
  CHECK_EQUAL(5000000, c.shutdown_max_us);
}

TEST(EcuConfigFile, DefaultsOfAMinimalFile) {
  EcuProgramConfig c;
  std::string err;
  CHECK_TEXT(config::parse_ecu_config(kMinimal, c, err), err.c_str());
  CHECK(c.can_interface.empty());
  CHECK_EQUAL(20000, c.app.period_us);
  DOUBLES_EQUAL(2.0, c.app.vehicle.brake_accel_m_s2, 0.0);  // max_accel / 2
  DOUBLES_EQUAL(2.0, c.tracking_error_limit_m, 0.0);
  CHECK_EQUAL(2000000, c.safe_stop_margin_us);
  CHECK(c.app.discretisation == app::Discretisation::Midpoint);
}

TEST(EcuConfigFile, WrittenJsonReadsBackEqual) {
  EcuProgramConfig a, b;
  std::string err;
  CHECK_TEXT(config::load_ecu_config(kPaper, a, err), err.c_str());
  CHECK_TEXT(config::parse_ecu_config(config::to_json_text(a), b, err), err.c_str());
  STRCMP_EQUAL(config::to_json_text(a).c_str(), config::to_json_text(b).c_str());
  STRCMP_EQUAL(a.can_interface.c_str(), b.can_interface.c_str());
  CHECK_EQUAL(a.app.period_us, b.app.period_us);
  DOUBLES_EQUAL(a.route.waypoints[2].psi_rad, b.route.waypoints[2].psi_rad, 0.0);
  CHECK_EQUAL(a.safe_stop_margin_us, b.safe_stop_margin_us);
}

TEST(EcuConfigFile, MessagesNameTheField) {
  STRCMP_EQUAL("ecu-config: route.speed_m_s must be > 0 (and <= 50)",
               error_for("\"speed_m_s\": 3", "\"speed_m_s\": 0").c_str());
  STRCMP_EQUAL("ecu-config: route.speed_m_s must be a number",
               error_for("\"speed_m_s\": 3", "\"speed_m_s\": \"fast\"").c_str());
  STRCMP_EQUAL("ecu-config: route.tracking_s is missing", error_for(", \"tracking_s\": 10", "").c_str());
  STRCMP_EQUAL("ecu-config: route.waypoints must have at least 2 waypoints",
               error_for("[[0, 0, 0], [20, 0, 0]]", "[[0, 0, 0]]").c_str());
  STRCMP_EQUAL("ecu-config: route.waypoints[1] must be [x_m, y_m, psi_rad] (3 finite numbers)",
               error_for("[20, 0, 0]", "[20, 0]").c_str());
  STRCMP_EQUAL("ecu-config: route.source must be \"config\" (the waypoints of this file are the only route source "
               "of this ECU; got \"can\")",
               error_for("\"route\": {", "\"route\": {\"source\": \"can\", ").c_str());
  STRCMP_EQUAL("ecu-config: route.kappa_max_per_m must be <= tan(vehicle.max_steer_rad) / vehicle.wheelbase_m",
               error_for("\"kappa_max_per_m\": 0.2", "\"kappa_max_per_m\": 0.5").c_str());
  STRCMP_EQUAL("ecu-config: rates.control_hz must be in [10, 10000]",
               error_for("\"control_hz\": 50", "\"control_hz\": 0").c_str());
  // Below 10 Hz the ECU step refuses the period (found by fuzz_ecu_config: 2 Hz was accepted here).
  STRCMP_EQUAL("ecu-config: rates.control_hz must be in [10, 10000]",
               error_for("\"control_hz\": 50", "\"control_hz\": 9.99").c_str());
  STRCMP_EQUAL("ecu-config: rates is missing", error_for("\"rates\": {\"control_hz\": 50},", "").c_str());
  STRCMP_EQUAL("ecu-config: vehicle.max_steer_rad must be in (0, 1.2]",
               error_for("\"max_steer_rad\": 0.6", "\"max_steer_rad\": 2").c_str());
  STRCMP_EQUAL("ecu-config: controller.type must be zero_error_eps or plain_eps (got \"lqr\")",
               error_for("zero_error_eps", "lqr").c_str());
  // The ECU ships the product controller only: the evaluation baselines are refused by name.
  STRCMP_EQUAL("ecu-config: controller.type must be zero_error_eps or plain_eps: the ECU ships the product "
               "controller only (got \"stanley\")",
               error_for("zero_error_eps", "stanley").c_str());
  STRCMP_EQUAL("ecu-config: can.interface must be an interface name of 1 to 15 characters",
               error_for("\"name\": \"t\",", "\"name\": \"t\", \"can\": {\"interface\": \"\"},").c_str());
  STRCMP_EQUAL("ecu-config: supervisor.resync_frames must be an integer in [1, 15]",
               error_for("\"name\": \"t\",", "\"name\": \"t\", \"supervisor\": {\"resync_frames\": 1.5},").c_str());
  STRCMP_EQUAL("ecu-config: timeouts.shutdown_s must be in [1e-6, 600]",
               error_for("\"name\": \"t\",", "\"name\": \"t\", \"timeouts\": {\"shutdown_s\": -1},").c_str());
  // Found by fuzz_ecu_config: a positive time below half a microsecond was accepted and rounded
  // to 0 us, which the supervisor refuses (margin) and which ends the shutdown wait at once.
  STRCMP_EQUAL("ecu-config: timeouts.shutdown_s must be in [1e-6, 600]",
               error_for("\"name\": \"t\",", "\"name\": \"t\", \"timeouts\": {\"shutdown_s\": 1e-9},").c_str());
  STRCMP_EQUAL("ecu-config: timeouts.safe_stop_margin_s must be in [1e-6, 60]",
               error_for("\"name\": \"t\",", "\"name\": \"t\", \"timeouts\": {\"safe_stop_margin_s\": 4e-7},").c_str());
  STRCMP_EQUAL("ecu-config: actuators.max_jerk_m_s3 must be in (0, 1000]",
               error_for("\"name\": \"t\",", "\"name\": \"t\", \"actuators\": {\"max_jerk_m_s3\": 0},").c_str());
  EcuProgramConfig c;
  std::string err;
  CHECK_FALSE(config::parse_ecu_config("{", c, err));
  STRCMP_CONTAINS("ecu-config: not valid JSON", err.c_str());
  CHECK_FALSE(config::parse_ecu_config("[1]", c, err));
  STRCMP_EQUAL("ecu-config: the top level must be an object", err.c_str());
  CHECK_FALSE(config::load_ecu_config("/nonexistent/ecu.json", c, err));
  STRCMP_EQUAL("ecu-config: cannot open /nonexistent/ecu.json", err.c_str());
}

TEST(EcuConfigFile, CommandLimitsComeFromTheDbcRanges) {
  using St = can::gen::SteeringCmd<double>;
  using Ac = can::gen::AccelCmd<double>;
  EcuProgramConfig c;
  std::string err;
  CHECK_TEXT(config::load_ecu_config(kPaper, c, err), err.c_str());
  // the paper's vehicle is inside every DBC range: its own limits hold
  ecu::EcuConfig<double> e = config::ecu_app_config(c);
  DOUBLES_EQUAL(0.6, e.limits.max_steer_rad, 0.0);
  DOUBLES_EQUAL(2.0, e.limits.max_steer_rate_rad_s, 0.0);
  DOUBLES_EQUAL(4.0, e.limits.max_accel_m_s2, 0.0);
  DOUBLES_EQUAL(-4.0, e.limits.min_accel_m_s2, 0.0);
  DOUBLES_EQUAL(2.0, e.supervisor.safe_stop_decel_m_s2, 0.0);
  CHECK_EQUAL(10000, e.period_us);
  // a vehicle beyond the DBC ranges is clamped to the generated tables' min/max
  c.app.vehicle.max_steer_rad = 1.2;
  c.app.vehicle.max_steer_rate_rad_s = 20.0;
  c.app.vehicle.max_accel_m_s2 = 20.0;
  c.app.vehicle.brake_accel_m_s2 = 20.0;
  e = config::ecu_app_config(c);
  DOUBLES_EQUAL(St::kSteerAngleCmd.max, e.limits.max_steer_rad, 0.0);
  DOUBLES_EQUAL(St::kSteerRateCmd.max, e.limits.max_steer_rate_rad_s, 0.0);
  DOUBLES_EQUAL(Ac::kAccelReq.max, e.limits.max_accel_m_s2, 0.0);
  DOUBLES_EQUAL(Ac::kAccelReq.min, e.limits.min_accel_m_s2, 0.0);
  CHECK_TRUE(ecu::validate(e.limits));
  // Found by fuzz_ecu_config: the SAFE_STOP deceleration was the vehicle's 20 m/s^2 although
  // ACCEL_REQ stops at -10, and EcuApp::configure refused the accepted file. It is clamped too.
  DOUBLES_EQUAL(-Ac::kAccelReq.min, e.supervisor.safe_stop_decel_m_s2, 0.0);
}

TEST(EcuConfigFile, SmallestTimesStayPositiveInMicroseconds) {
  std::string text = kMinimal;
  const std::string name_field = "\"name\": \"t\",";
  text.replace(text.find(name_field), name_field.size(),
               "\"name\": \"t\", \"timeouts\": {\"safe_stop_margin_s\": 1e-6, \"shutdown_s\": 1e-6},");
  EcuProgramConfig c;
  std::string err;
  CHECK_TEXT(config::parse_ecu_config(text, c, err), err.c_str());
  CHECK_EQUAL(1, c.safe_stop_margin_us);
  CHECK_EQUAL(1, c.shutdown_max_us);
  CHECK_TRUE(ecu::validate(config::ecu_app_config(c).supervisor));
}

TEST_GROUP(RoutePlanning){};

TEST(RoutePlanning, PaperRouteAndFailingStages) {
  EcuProgramConfig c;
  std::string err;
  CHECK_TEXT(config::load_ecu_config(kPaper, c, err), err.c_str());
  auto traj = std::make_unique<config::RouteTrajectory>();
  CHECK(config::plan_route(c.route, *traj).ok());
  DOUBLES_EQUAL(78.53, traj->length_m(), 0.01);  // README: the 78.5 m path
  config::RouteSpec bad = c.route;
  bad.kappa_max_per_m = -1.0;
  CHECK(config::plan_route(bad, *traj).stage == config::RouteStage::Limits);
  bad = c.route;
  bad.waypoints.resize(1);
  CHECK(config::plan_route(bad, *traj).stage == config::RouteStage::Waypoints);
  bad = c.route;
  bad.speed_m_s = 0.0;
  CHECK(config::plan_route(bad, *traj).stage == config::RouteStage::Trajectory);
}

// Issue 10: route.profile (the scenario reader's fields) plans a profiled route, which the
// file writer writes back; a bad field is named.
TEST(RoutePlanning, ProfiledRoute) {
  std::string text = kMinimal;
  const std::string from = R"("tracking_s": 10})";
  text.replace(text.find(from), from.size(),
               R"("tracking_s": 30, "profile": {"v_start_m_s": 0, "stop_at_end": true, "accel_max_m_s2": 1.5,
               "decel_max_m_s2": 2, "jerk_max_m_s3": 2, "lat_accel_max_m_s2": 2}})");
  EcuProgramConfig c;
  std::string err;
  CHECK_TEXT(config::parse_ecu_config(text, c, err), err.c_str());
  CHECK(c.route.has_profile);
  auto traj = std::make_unique<config::RouteTrajectory>();
  CHECK(config::plan_route(c.route, *traj).ok());
  CHECK(traj->profiled());
  ReferenceDerivatives<double> d;
  CHECK(traj->evaluate(traj->duration_s() + 1.0, d) == Status::Ok);
  CHECK(d.at_goal);
  EcuProgramConfig back;
  CHECK_TEXT(config::parse_ecu_config(config::to_json_text(c), back, err), err.c_str());
  CHECK(back.route.has_profile);
  DOUBLES_EQUAL(1.5, back.route.profile.accel_max_m_s2, 0.0);
  const std::string e = error_for(R"("tracking_s": 10})", R"("tracking_s": 10, "profile": {"v_start_m_s": 0}})");
  STRCMP_CONTAINS("route.profile.stop_at_end is missing", e.c_str());
}

// supervisor.max_step_gap_periods (STEP_DEADLINE_MISSED) and supervisor.pose_jump_max_m/_rad
// (POSE_JUMP): defaults 5 periods, 0.5 m, 0.1 rad; the step gap scales with the period, the pose
// check uses the vehicle's wheelbase; out-of-range values are refused by name.
TEST(EcuConfigFile, StepGapAndPoseJumpLimits) {
  EcuProgramConfig c;
  std::string err;
  CHECK_TEXT(config::load_ecu_config(kPaper, c, err), err.c_str());
  ecu::EcuConfig<double> e = config::ecu_app_config(c);
  CHECK_EQUAL(50000, e.max_step_gap_us);  // 5 periods of 10 ms
  DOUBLES_EQUAL(0.5, e.pose_check.max_position_dev_m, 0.0);
  DOUBLES_EQUAL(0.1, e.pose_check.max_heading_dev_rad, 0.0);
  DOUBLES_EQUAL(2.5, e.pose_check.wheelbase_m, 0.0);
  std::string text = kMinimal;
  const std::string name_field = "\"name\": \"t\",";
  text.replace(text.find(name_field), name_field.size(),
               "\"name\": \"t\", \"supervisor\": {\"max_step_gap_periods\": 8, \"pose_jump_max_m\": 0.25, "
               "\"pose_jump_max_rad\": 0.05},");
  CHECK_TEXT(config::parse_ecu_config(text, c, err), err.c_str());
  e = config::ecu_app_config(c);
  CHECK_EQUAL(8 * c.app.period_us, e.max_step_gap_us);
  DOUBLES_EQUAL(0.25, e.pose_check.max_position_dev_m, 0.0);
  DOUBLES_EQUAL(0.05, e.pose_check.max_heading_dev_rad, 0.0);
  EcuProgramConfig back;
  CHECK_TEXT(config::parse_ecu_config(config::to_json_text(c), back, err), err.c_str());
  CHECK_EQUAL(8U, back.max_step_gap_periods);
  DOUBLES_EQUAL(0.25, back.pose_jump_max_m, 0.0);
  STRCMP_EQUAL("ecu-config: supervisor.max_step_gap_periods must be an integer in [2, 1000]",
               error_for("\"name\": \"t\",", "\"name\": \"t\", \"supervisor\": {\"max_step_gap_periods\": 1},").c_str());
  STRCMP_EQUAL("ecu-config: supervisor.pose_jump_max_m must be in (0, 100]",
               error_for("\"name\": \"t\",", "\"name\": \"t\", \"supervisor\": {\"pose_jump_max_m\": 0},").c_str());
  STRCMP_EQUAL("ecu-config: supervisor.pose_jump_max_rad must be in (0, 3.2]",
               error_for("\"name\": \"t\",", "\"name\": \"t\", \"supervisor\": {\"pose_jump_max_rad\": 4},").c_str());
}
