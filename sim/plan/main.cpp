// ztrack-plan: plans CC-Dubins or CC-Reeds-Shepp paths through oriented waypoints, prints JSON.
//   ztrack-plan [--planner cc_dubins|cc_reeds_shepp] --kappa-max K --sigma-max S [--speed V]
//               [--sample DT] x0 y0 th0 x1 y1 th1 [...]
//   ztrack-plan batch [--planner P]  (stdin lines "x0 y0 th0 x1 y1 th1 kappa_max sigma_max")
// Exit status: 0 on success, 2 on bad arguments or a failed plan (message on stderr).
#include <iostream>
#include <string>

#include "plan_cli.hpp"

namespace {

int run_batch(ztrack_plan::PlannerKind planner) {
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines are skipped
    std::cout << ztrack_plan::run_batch_line(line, planner).dump() << '\n';
  }
  std::cout.flush();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ztrack_plan::PlanCommand cmd;
  if (const int rc = ztrack_plan::parse_plan_command_line(argc, argv, cmd); rc >= 0) return rc;
  if (cmd.batch) return run_batch(cmd.request.planner);
  nlohmann::json out;
  std::string error;
  if (!ztrack_plan::run_plan(cmd.request, out, error)) {
    std::cerr << "ztrack-plan: " << error << '\n';
    return 2;
  }
  std::cout << out.dump() << '\n';
  return 0;
}
