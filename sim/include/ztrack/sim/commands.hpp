// The ztrack-sim subcommands that are programs of their own, each a composition root
// with its own command line (argv[0] is the subcommand's name); each returns the exit
// status (0 success, 1 set-up or I/O failure, 2 bad usage or invalid input).
#pragma once

namespace ztrack {
namespace sim {

/// `ztrack-sim vehicle`: the simulated vehicle on SocketCAN (sim/vehicle_can.cpp).
int vehicle_main(int argc, char** argv);

/// `ztrack-sim sitl`: ztrack-ecu's application and loop against the simulated vehicle on
/// the in-memory loopback bus (sim/sitl.cpp).
int sitl_main(int argc, char** argv);

/// `ztrack-sim ecu-config`: the ECU configuration of a scenario, or the check that a
/// given one agrees with it (sim/src/cmd_ecu_config.cpp).
int ecu_config_main(int argc, char** argv);

}  // namespace sim
}  // namespace ztrack
