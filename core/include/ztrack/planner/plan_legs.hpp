// Multi-waypoint planning written once for every planner with plan(start, goal, out) that
// appends one leg (CC-Dubins, CC-Reeds-Shepp): the legs are planned in order and their
// headings kept continuous (unwrapped) across the waypoints (subsec:Waypoint-Following-Clothoids).
#pragma once

#include <cstddef>

#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/planner/segment_eval.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace planner {

/// Appends every segment of `leg` to `out`; CapacityExceeded (out unchanged) if they do not fit.
/// Cost: one copy per segment.
template <class S, std::size_t M, std::size_t N>
Status append_path(const CcPath<S, M>& leg, CcPath<S, N>& out) {
  if (out.size() + leg.size() > N) return Status::CapacityExceeded;
  for (std::size_t i = 0; i < leg.size(); ++i) (void)out.push(leg[i]);
  return Status::Ok;
}

/// Clears out, then appends planner.plan(waypoints[i] -> waypoints[i+1]) for every leg; each leg
/// starts exactly on its waypoint (plan() verified the residual) with the heading of the path's
/// end, so headings stay continuous (unwrapped) across legs. The caller checks its own readiness
/// and n >= 2; on any error out is left empty and the leg's Status returned. Cost: one plan() per leg.
template <class S, class Planner, std::size_t N>
Status plan_waypoint_legs(const Planner& planner, const Pose2<S>* waypoints, std::size_t n, CcPath<S, N>& out) {
  out.clear();
  if (waypoints == nullptr || n < 2) return Status::InvalidArgument;
  Pose2<S> leg_start = waypoints[0];
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Status st = planner.plan(leg_start, waypoints[i + 1], out);
    if (st != Status::Ok) {
      out.clear();
      return st;
    }
    const S end_psi = out.empty() ? leg_start.psi_rad : end_pose(out[out.size() - 1]).psi_rad;
    Pose2<S> next = waypoints[i + 1];
    const S turns = m::floor((end_psi - next.psi_rad) / m::two_pi<S>() + c<S>(0.5));
    next.psi_rad = next.psi_rad + turns * m::two_pi<S>();
    leg_start = next;
  }
  return Status::Ok;
}

}  // namespace planner
}  // namespace ztrack
