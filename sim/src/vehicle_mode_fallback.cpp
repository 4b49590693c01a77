// Weak fallback for the vehicle subcommand when the CAN vehicle mode is not linked in.
#include <cstdio>

#include "ztrack/sim/vehicle_mode.hpp"

__attribute__((weak)) int ztrack_sim_vehicle_main(int /*argc*/, char** /*argv*/) {
  std::fprintf(stderr, "vehicle mode not built\n");
  return 2;
}
