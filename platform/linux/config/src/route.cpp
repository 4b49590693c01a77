// Route planning: planner + trajectory (see route.hpp).
#include "ztrack/config/route.hpp"

#include <memory>

#include "ztrack/planner/cc_dubins.hpp"

namespace ztrack {
namespace config {

RouteResult plan_route(const RouteSpec& r, RouteTrajectory& out) {
  planner::CcLimits<double> lim;
  lim.kappa_max_per_m = r.kappa_max_per_m;
  lim.sigma_max_per_m2 = r.sigma_max_per_m2;
  planner::CcPlanner<double> pl;
  Status st = pl.configure(lim);
  if (st != Status::Ok) return {RouteStage::Limits, st};
  auto path = std::make_unique<planner::CcPath<double, kRouteCapacity>>();
  st = pl.plan_waypoints(r.waypoints.data(), r.waypoints.size(), *path);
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
