// Links only the weak fallback of the vehicle subcommand: it must print
// "vehicle mode not built" and return 2; this program exits 0 exactly then.
#include <cstdio>

#include "ztrack/sim/vehicle_mode.hpp"

int main() {
  char arg0[] = "vehicle";
  char* argv[] = {arg0, nullptr};
  const int rc = ztrack_sim_vehicle_main(1, argv);
  std::printf("fallback returned %d\n", rc);
  return rc == 2 ? 0 : 1;
}
