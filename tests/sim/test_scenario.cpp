// Pins the scenario loader: the shipped paper scenario, defaults, overrides, and the
// message for each kind of invalid file.
#include <string>

#include "ztrack/sim/scenario.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::sim;

static const std::string kSrc = ZTRACK_SOURCE_DIR;

TEST_GROUP(Scenario){};

/// A scenario file with only the required keys (Stanley at 50 Hz, 2 m/s on a 10 m line,
/// kappa_max 0.2 1/m), with vehicle.max_steer_rad given as text.
static std::string minimal_scenario(const char* max_steer_rad) {
  return std::string(R"({"name": "m", "duration_s": 5,
    "vehicle": {"wheelbase_m": 2.5, "max_steer_rad": )") +
         max_steer_rad + R"(, "max_steer_rate_rad_s": 2, "max_accel_m_s2": 4},
    "trajectory": {"waypoints": [[0,0,0],[10,0,0]], "speed_m_s": 2, "kappa_max_per_m": 0.2, "sigma_max_per_m2": 0.05},
    "controller": {"type": "stanley", "rate_hz": 50},
    "initial_state": {"x_m": 0, "y_m": 0, "psi_rad": 0, "v_m_s": 0}})";
}

TEST(Scenario, PaperScenarioLoads) {
  Scenario s;
  std::string err;
  CHECK_TRUE(load_scenario(kSrc + "/scenarios/paper.json", s, err));
  STRCMP_EQUAL("", err.c_str());
  STRCMP_EQUAL("paper", s.name.c_str());
  LONGS_EQUAL(3, s.waypoints.size());
  DOUBLES_EQUAL(3.92699, s.waypoints[1].psi_rad, 1e-12);
  DOUBLES_EQUAL(5.0, s.speed_m_s, 0.0);
  DOUBLES_EQUAL(0.2, s.kappa_max_per_m, 0.0);
  DOUBLES_EQUAL(0.05, s.sigma_max_per_m2, 0.0);
  DOUBLES_EQUAL(5.0, s.app.eps.eps_m, 0.0);
  DOUBLES_EQUAL(100.0, s.rate_hz, 0.0);
  LONGS_EQUAL(10000, s.app.period_us);
  CHECK_EQUAL(int(app::ControllerType::ZeroErrorEps), int(s.app.controller));
  CHECK_EQUAL(int(app::Discretisation::Midpoint), int(s.app.discretisation));
  DOUBLES_EQUAL(2.5, s.plant.wheelbase_m, 0.0);
  DOUBLES_EQUAL(-8.0, s.initial.y_m, 0.0);
  CHECK_FALSE(s.noise.enabled());
}

TEST(Scenario, MinimalFileTakesDefaults) {
  Scenario s;
  std::string err;
  const std::string text = minimal_scenario("0.6");
  CHECK_TRUE(parse_scenario(text, s, err));
  CHECK_EQUAL(int(app::ControllerType::Stanley), int(s.app.controller));
  LONGS_EQUAL(20000, s.app.period_us);
  DOUBLES_EQUAL(5.0, s.app.eps.eps_m, 0.0);
  DOUBLES_EQUAL(2.0, s.app.vehicle.brake_accel_m_s2, 0.0);
  LONGS_EQUAL(10, s.plant.substeps);
  DOUBLES_EQUAL(0.0, s.plant.tau_steer_s, 0.0);
}

TEST(Scenario, RateOverride) {
  Scenario s;
  std::string err;
  CHECK_TRUE(set_rate(s, 3.0, err));
  LONGS_EQUAL(333333, s.app.period_us);
  CHECK_FALSE(set_rate(s, 0.5, err));
  STRCMP_CONTAINS("rate_hz", err.c_str());
}

static void expect_invalid(const char* file, const char* message) {
  Scenario s;
  std::string err;
  CHECK_FALSE(load_scenario(kSrc + "/tests/sim/invalid/" + file, s, err));
  STRCMP_CONTAINS(message, err.c_str());
}

TEST(Scenario, InvalidFilesNameTheField) {
  expect_invalid("missing_speed.json", "scenario: trajectory.speed_m_s is missing");
  expect_invalid("speed_wrong_type.json", "scenario: trajectory.speed_m_s must be a number");
  expect_invalid("speed_zero.json", "scenario: trajectory.speed_m_s must be > 0");
  expect_invalid("eps_zero.json", "scenario: controller.eps_m must be > 0");
  expect_invalid("one_waypoint.json", "scenario: trajectory.waypoints must have at least 2 waypoints");
  expect_invalid("bad_waypoint.json", "scenario: trajectory.waypoints[1]");
  expect_invalid("steer_limit.json", "scenario: vehicle.max_steer_rad must be in (0, 1.2]");
  expect_invalid("unknown_controller.json", "scenario: controller.type must be one of");
  expect_invalid("rate_zero.json", "scenario: controller.rate_hz");
  expect_invalid("missing_vehicle.json", "scenario: vehicle is missing");
  expect_invalid("bool_speed.json", "scenario: initial_state.v_m_s must be a number");
  expect_invalid("not_json.json", "scenario: not valid JSON");
  expect_invalid("no_such_file.json", "scenario: cannot open");
}

TEST(Scenario, CurvatureBeyondSteeringIsRefused) {
  Scenario s;
  std::string err;
  const std::string text = minimal_scenario("0.2");
  CHECK_FALSE(parse_scenario(text, s, err));
  STRCMP_CONTAINS("trajectory.kappa_max_per_m must be <= tan(vehicle.max_steer_rad)", err.c_str());
}
