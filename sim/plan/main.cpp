// ztrack-plan: plans CC-Dubins paths through oriented waypoints and prints JSON.
//   ztrack-plan --kappa-max K --sigma-max S [--speed V] [--sample DT] x0 y0 th0 x1 y1 th1 [...]
//   ztrack-plan batch   (stdin lines "x0 y0 th0 x1 y1 th1 kappa_max sigma_max")
// Exit status: 0 on success, 2 on bad arguments or a failed plan (message on stderr).
#include <iostream>
#include <string>
#include <vector>

#include "plan_cli.hpp"

namespace {

constexpr const char* kUsage =
    "usage: ztrack-plan --kappa-max K --sigma-max S [--speed V] [--sample DT] x0 y0 th0 x1 y1 th1 [x y th ...]\n"
    "       ztrack-plan batch < lines of 'x0 y0 th0 x1 y1 th1 kappa_max sigma_max'\n"
    "  K in 1/m, S (sharpness dkappa/ds) in 1/m^2, V in m/s (default 1), DT in s; headings in rad.\n";

int run_batch() {
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines are skipped
    std::cout << ztrack_plan::run_batch_line(line).dump() << '\n';
  }
  std::cout.flush();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
    std::cout << kUsage;
    return 0;
  }
  if (!args.empty() && args[0] == "batch") {
    if (args.size() != 1) {
      std::cerr << "ztrack-plan: batch takes no further arguments\n" << kUsage;
      return 2;
    }
    return run_batch();
  }
  ztrack_plan::PlanRequest req;
  std::string error;
  if (!ztrack_plan::parse_plan_args(args, req, error)) {
    std::cerr << "ztrack-plan: " << error << '\n' << kUsage;
    return 2;
  }
  nlohmann::json out;
  if (!ztrack_plan::run_plan(req, out, error)) {
    std::cerr << "ztrack-plan: " << error << '\n';
    return 2;
  }
  std::cout << out.dump() << '\n';
  return 0;
}
