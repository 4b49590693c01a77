// Route planning: planner + trajectory (see route.hpp).
#include "ztrack/config/route.hpp"

#include <memory>

#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/cc_reeds_shepp.hpp"
#include "ztrack/planner/plan_legs.hpp"

namespace ztrack {
namespace config {

const char* to_string(RoutePlanner p) { return p == RoutePlanner::CcReedsShepp ? "cc_reeds_shepp" : "cc_dubins"; }

bool parse_route_planner(const std::string& name, RoutePlanner& out) {
  if (name == "cc_dubins") {
    out = RoutePlanner::CcDubins;
    return true;
  }
  if (name == "cc_reeds_shepp") {
    out = RoutePlanner::CcReedsShepp;
    return true;
  }
  return false;
}

RoutePlanner leg_planner(const RouteSpec& r, std::size_t i) {
  return i < r.leg_planners.size() ? r.leg_planners[i] : r.planner;
}

RouteResult plan_route(const RouteSpec& r, RouteTrajectory& out) {
  planner::CcLimits<double> lim;
  lim.kappa_max_per_m = r.kappa_max_per_m;
  lim.sigma_max_per_m2 = r.sigma_max_per_m2;
  planner::CcPlanner<double> pl;
  Status st = pl.configure(lim);
  if (st != Status::Ok) return {RouteStage::Limits, st};
  planner::CcRsPlanner<double> rs;
  st = rs.configure(lim);
  if (st != Status::Ok) return {RouteStage::Limits, st};
  using Path = planner::CcPath<double, kRouteCapacity>;
  auto path = std::make_unique<Path>();
  const std::size_t n = r.waypoints.size();
  bool any_rs = false;
  for (std::size_t i = 0; i + 1 < n; ++i) any_rs = any_rs || leg_planner(r, i) == RoutePlanner::CcReedsShepp;
  if (!any_rs) {
    st = pl.plan_waypoints(r.waypoints.data(), n, *path);  // CC-Dubins throughout, as before
  } else {
    st = planner::plan_waypoint_legs_by<double>(
        [&](std::size_t i, const Pose2<double>& a, const Pose2<double>& b, Path& o) {
          return leg_planner(r, i) == RoutePlanner::CcReedsShepp ? rs.plan(a, b, o) : pl.plan(a, b, o);
        },
        r.waypoints.data(), n, *path);
  }
  if (st != Status::Ok) return {RouteStage::Waypoints, st};
  if (r.has_profile) {
    trajectory::ProfileLimits<double> pl_lim = r.profile;
    pl_lim.speed_m_s = r.speed_m_s;
    st = out.build(*path, pl_lim);
  } else {
    st = out.build(*path, r.speed_m_s);
  }
  if (st != Status::Ok) return {RouteStage::Trajectory, st};
  return {};
}

}  // namespace config
}  // namespace ztrack
