// The route a run follows and the one planning function every program uses: CC-Dubins
// through the oriented waypoints (core planner), then the time-indexed CC trajectory at
// constant speed (core trajectory). Host code (the path is planned at start-up, with a
// heap-allocated path buffer); ztrack-ecu plans its route with it, the simulator its
// scenario's reference.
#pragma once

#include <cstddef>
#include <vector>

#include "ztrack/math/pose.hpp"
#include "ztrack/status.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

namespace ztrack {
namespace config {

/// Segment capacity of a planned route (16 waypoints at most, a few segments each).
constexpr std::size_t kRouteCapacity = 192;
/// At most this many waypoints in a route.
constexpr std::size_t kMaxWaypoints = 16;
using RouteTrajectory = trajectory::CcTrajectory<double, kRouteCapacity, trajectory::profile_capacity(kRouteCapacity)>;

/// Oriented waypoints and the limits of the CC path through them.
struct RouteSpec {
  std::vector<Pose2<double>> waypoints;  ///< [x_m, y_m, psi_rad], 2 to kMaxWaypoints
  double speed_m_s{5.0};                 ///< constant reference speed v (eq:trajectory_spacing)
  double kappa_max_per_m{0.2};           ///< curvature limit of the CC turns
  double sigma_max_per_m2{0.05};         ///< sharpness per arc length dkappa/ds
  bool has_profile{false};               ///< drive the path with the speed profile below (else constant speed)
  trajectory::ProfileLimits<double> profile{};  ///< its limits (profile.speed_m_s is speed_m_s)
};

/// Which stage of planning refused the route.
enum class RouteStage { None, Limits, Waypoints, Trajectory };

/// Result of plan_route: the stage that failed (None on success) and its Status.
struct RouteResult {
  RouteStage stage{RouteStage::None};
  Status status{Status::Ok};
  bool ok() const { return stage == RouteStage::None; }
};

/// Plans the CC path through r.waypoints under (kappa_max, sigma_max) and builds `out`
/// at r.speed_m_s (or with the jerk-limited speed profile r.profile, docs/speed-profile.md); on failure names the stage (limits refused by the planner, waypoints
/// not connectable or over capacity, trajectory not buildable). Cost: one CC-Dubins
/// query per leg (about 1 us each) plus the trajectory build, O(segments).
RouteResult plan_route(const RouteSpec& r, RouteTrajectory& out);

}  // namespace config
}  // namespace ztrack
