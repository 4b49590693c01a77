// `ztrack-sim vehicle ...`: the simulated vehicle on a CAN bus, talking to a separate ECU
// process. Provided by sim/vehicle_can*.cpp when built; otherwise a weak fallback prints
// "vehicle mode not built" and returns 2.
#pragma once

/// Entry point of the vehicle subcommand (argv[0] is "vehicle"); returns the exit code.
int ztrack_sim_vehicle_main(int argc, char** argv);
