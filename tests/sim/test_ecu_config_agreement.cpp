// A scenario and an ECU configuration that describe the same run agree: the ECU
// configuration derived from scenarios/paper.json is the shipped config/ecu/paper.json
// (every field, the JSON text too), the derived configuration of every shipped scenario
// agrees with its scenario, and a configuration that differs in one field is named.
#include <string>

#include "ztrack/config/ecu_config.hpp"
#include "ztrack/sim/ecu_config_from_scenario.hpp"
#include "ztrack/sim/scenario.hpp"

// last: its memory-leak macros must not see the standard headers
#include "CppUTest/TestHarness.h"

using namespace ztrack;

namespace {

const std::string kRoot = ZTRACK_SOURCE_DIR;

}  // namespace

TEST_GROUP(EcuConfigAgreement){};

TEST(EcuConfigAgreement, PaperScenarioGivesTheShippedPaperConfig) {
  sim::Scenario s;
  std::string err;
  CHECK_TEXT(sim::load_scenario(kRoot + "/scenarios/paper.json", s, err), err.c_str());
  config::EcuProgramConfig shipped, derived;
  CHECK_TEXT(config::load_ecu_config(kRoot + "/config/ecu/paper.json", shipped, err), err.c_str());
  CHECK_TEXT(sim::ecu_config_from_scenario(s, "vcan0", derived, err), err.c_str());
  STRCMP_EQUAL("", sim::disagreement(s, shipped).c_str());
  STRCMP_EQUAL("", sim::disagreement(s, derived).c_str());
  // the fields the scenario does not describe: derived = shipped as well
  DOUBLES_EQUAL(20.9, derived.tracking_error_limit_m, 0.0);  // ceil(2 x 9.434 + 2, 0.1 m)
  STRCMP_EQUAL(config::to_json_text(shipped).c_str(), config::to_json_text(derived).c_str());
}

TEST(EcuConfigAgreement, EveryShippedScenarioAgreesWithItsDerivedConfig) {
  for (const char* name : {"paper", "straight", "slalom", "uturn", "figure8"}) {
    sim::Scenario s;
    std::string err;
    CHECK_TEXT(sim::load_scenario(kRoot + "/scenarios/" + name + ".json", s, err), err.c_str());
    config::EcuProgramConfig c, back;
    CHECK_TEXT(sim::ecu_config_from_scenario(s, "", c, err), err.c_str());
    CHECK_TEXT(config::parse_ecu_config(config::to_json_text(c), back, err), err.c_str());
    STRCMP_EQUAL_TEXT("", sim::disagreement(s, back).c_str(), name);
    CHECK(back.tracking_error_limit_m >= 2.0);
  }
}

TEST(EcuConfigAgreement, OneDifferentFieldIsNamed) {
  sim::Scenario s;
  std::string err;
  CHECK_TEXT(sim::load_scenario(kRoot + "/scenarios/paper.json", s, err), err.c_str());
  config::EcuProgramConfig c;
  CHECK_TEXT(config::load_ecu_config(kRoot + "/config/ecu/paper.json", c, err), err.c_str());
  config::EcuProgramConfig d = c;
  d.route.speed_m_s = 6.0;
  STRCMP_EQUAL("ecu-config route.speed_m_s = 6 differs from scenario trajectory.speed_m_s = 5",
               sim::disagreement(s, d).c_str());
  d = c;
  d.route.waypoints[2].y_m = 0.5;
  STRCMP_CONTAINS("route.waypoints[2][1] = 0.5 differs from scenario trajectory.waypoints[2][1] = 0",
                  sim::disagreement(s, d).c_str());
  d = c;
  CHECK(config::set_ecu_rate(d, 50.0, err));
  STRCMP_CONTAINS("rates.control_hz = 50", sim::disagreement(s, d).c_str());
  d = c;
  d.app.controller = app::ControllerType::PlainEps;
  STRCMP_CONTAINS("controller.type = plain_eps", sim::disagreement(s, d).c_str());
  d = c;
  d.tracking_s = 25.0;
  STRCMP_CONTAINS("route.tracking_s = 25 differs from scenario duration_s = 60", sim::disagreement(s, d).c_str());
}
