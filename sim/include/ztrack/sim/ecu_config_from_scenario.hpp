// Scenarios and ECU configurations that describe the same run (docs/ecu-config.md,
// "Scenario and ECU configuration"): the ECU configuration derived from a scenario, and
// the check that a given pair agrees (ztrack-sim sitl refuses a pair that does not).
#pragma once

#include <string>

#include "ztrack/config/ecu_config.hpp"
#include "ztrack/sim/scenario.hpp"

namespace ztrack {
namespace sim {

/// The ECU configuration of the scenario's run: its name, vehicle limits, controller and
/// gains, control rate, route and tracking time (duration_s); tracking-error trip
/// max(2, 2 x start offset + 2) m rounded up to 0.1 m (the start offset is the distance of
/// initial_state to x_r(0): the paper's vehicle starts 9.4 m off, and the application's
/// default of 2 m would trip at engagement); can.interface = iface; the rest the
/// defaults. False with a message if the scenario's route cannot be planned.
bool ecu_config_from_scenario(const Scenario& s, const std::string& iface, config::EcuProgramConfig& out,
                              std::string& error);

/// "" if `cfg` describes the scenario's run (same rate, vehicle limits, controller and
/// gains, route and tracking time, compared exactly), else the first field that differs,
/// e.g. "ecu-config route.speed_m_s = 6 differs from scenario trajectory.speed_m_s = 5".
std::string disagreement(const Scenario& s, const config::EcuProgramConfig& cfg);

}  // namespace sim
}  // namespace ztrack
