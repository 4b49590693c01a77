// The scenario's reference through the shared route planning (config::plan_route).
#include "ztrack/sim/reference_build.hpp"

namespace ztrack {
namespace sim {

bool build_reference(const Scenario& s, SimTrajectory& out, std::string& error) {
  const config::RouteResult r = config::plan_route(route_of(s), out);
  switch (r.stage) {
    case config::RouteStage::None: return true;
    case config::RouteStage::Limits:
      error = std::string("scenario: trajectory limits rejected by the planner (") + to_string(r.status) + ")";
      break;
    case config::RouteStage::Waypoints:
      error = std::string("scenario: trajectory.waypoints cannot be connected (") + to_string(r.status) + ")";
      break;
    case config::RouteStage::Trajectory:
      error = std::string("scenario: trajectory could not be built (") + to_string(r.status) + ")";
      break;
  }
  return false;
}

}  // namespace sim
}  // namespace ztrack
