// A planted violation (tests/arch): a platform program that includes the simulator.
#include "vehicle_can_node.hpp"
#include "ztrack/sim/scenario.hpp"
