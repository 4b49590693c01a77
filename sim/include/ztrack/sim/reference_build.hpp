// From a scenario's waypoints and limits to the time-indexed CC trajectory the
// controller tracks (planner: CC-Dubins through the waypoints; trajectory: at speed v).
#pragma once

#include <cstddef>
#include <string>

#include "ztrack/sim/scenario.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

namespace ztrack {
namespace sim {

/// Segment capacity of the simulator's path (16 waypoints at most, a few segments each).
constexpr std::size_t kPathCapacity = 192;
using SimTrajectory = trajectory::CcTrajectory<double, kPathCapacity>;

/// Plans the CC path through the scenario's waypoints and builds the trajectory at
/// speed_m_s; false with a message naming the problem if planning or building fails.
bool build_reference(const Scenario& s, SimTrajectory& out, std::string& error);

}  // namespace sim
}  // namespace ztrack
