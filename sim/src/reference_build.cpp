// Planner + trajectory glue for the simulator.
#include "ztrack/sim/reference_build.hpp"

#include <memory>

#include "ztrack/planner/cc_dubins.hpp"

namespace ztrack {
namespace sim {

bool build_reference(const Scenario& s, SimTrajectory& out, std::string& error) {
  planner::CcLimits<double> lim;
  lim.kappa_max_per_m = s.kappa_max_per_m;
  lim.sigma_max_per_m2 = s.sigma_max_per_m2;
  planner::CcPlanner<double> pl;
  Status st = pl.configure(lim);
  if (st != Status::Ok) {
    error = std::string("scenario: trajectory limits rejected by the planner (") + to_string(st) + ")";
    return false;
  }
  auto path = std::make_unique<planner::CcPath<double, kPathCapacity>>();
  st = pl.plan_waypoints(s.waypoints.data(), s.waypoints.size(), *path);
  if (st != Status::Ok) {
    error = std::string("scenario: trajectory.waypoints cannot be connected (") + to_string(st) + ")";
    return false;
  }
  st = out.build(*path, s.speed_m_s);
  if (st != Status::Ok) {
    error = std::string("scenario: trajectory could not be built (") + to_string(st) + ")";
    return false;
  }
  return true;
}

}  // namespace sim
}  // namespace ztrack
