// From a scenario's waypoints and limits to the time-indexed CC trajectory the
// controller tracks: config::plan_route (platform/linux/config/route.hpp), the one
// planning function the simulator and ztrack-ecu share.
#pragma once

#include <cstddef>
#include <string>

#include "ztrack/config/route.hpp"
#include "ztrack/sim/scenario.hpp"

namespace ztrack {
namespace sim {

/// Segment capacity of the simulator's path (the route capacity).
constexpr std::size_t kPathCapacity = config::kRouteCapacity;
using SimTrajectory = config::RouteTrajectory;

/// Plans the CC path through the scenario's waypoints and builds the trajectory at
/// speed_m_s; false with a message naming the problem if planning or building fails.
bool build_reference(const Scenario& s, SimTrajectory& out, std::string& error);

}  // namespace sim
}  // namespace ztrack
