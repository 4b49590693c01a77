// Planning of a received route on the ECU (docs/routes.md): the verified wire route
// (route::RouteRaw) into a time-indexed CC trajectory, in one of three ways:
//  * as received: CC-Dubins legs through its waypoints (CC-Reeds-Shepp when a waypoint is
//    flagged REVERSE), at the cruise speed or with its jerk-limited speed profile;
//  * engage from anywhere (not TRACKING): when the vehicle's pose is off the first waypoint by
//    more than on_start_max_m / on_start_max_rad, a forward CC-Dubins approach from the pose
//    to the first waypoint is planned in front of the route;
//  * join while TRACKING: the current reference is kept from the cut time t_cut (the step at
//    which the route was submitted) up to the first point of zero curvature at least
//    max(join_lead_min_m, v join_lead_s) ahead of the reference at t_cut (a line, or a
//    joint where a CC turn starts or ends: CC-Dubins turns start and end with kappa = 0), and
//    a CC-Dubins leg from there onto the first waypoint ahead of the join point follows, then
//    the route's own legs. The kept part is cut from the current path (same segments, the
//    first one shortened at t_cut), so the joined reference equals the old one from t_cut to the
//    join, and at the join position, heading and curvature (0) are continuous; the join
//    keeps the constant speed of the current reference (a speed-profiled reference, a
//    profiled route or a cruise speed that differs by more than 1 mm/s is INFEASIBLE while
//    TRACKING: the speed would not be continuous).
// Allocation-free; the scratch path lives in the RoutePlanner object. Cost: one CC-Dubins
// query per leg (about 1 us each on the host) plus the trajectory build, O(segments).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/cc_reeds_shepp.hpp"
#include "ztrack/planner/plan_legs.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/planner/segment_eval.hpp"
#include "ztrack/route/route_codec.hpp"
#include "ztrack/route/route_result.hpp"
#include "ztrack/status.hpp"
#include "ztrack/trajectory/speed_profile.hpp"
#include "ztrack/trajectory/trajectory_sample.hpp"

namespace ztrack {
namespace ecu {

/// Thresholds of engage-from-anywhere and of the join while TRACKING.
template <class S>
struct RoutePlanConfig {
  S on_start_max_m{c<S>(0.5)};     ///< pose within this of the first waypoint (and heading below): no approach (> 0)
  S on_start_max_rad{c<S>(0.1)};   ///< heading tolerance of "on the route's start" (> 0)
  S join_lead_s{c<S>(1.0)};        ///< the join lies at least this much travel time ahead of the cut (>= 0)
  S join_lead_min_m{c<S>(2.0)};    ///< and at least this far ahead (> 0)
  bool engage_from_anywhere{true}; ///< plan the approach from the pose (else the route as received)
};

/// True if every field is finite and in range.
template <class S>
bool valid(const RoutePlanConfig<S>& c) {
  return m::isfinite(c.on_start_max_m) && c.on_start_max_m > S(0) && m::isfinite(c.on_start_max_rad) &&
         c.on_start_max_rad > S(0) && m::isfinite(c.join_lead_s) && c.join_lead_s >= S(0) &&
         m::isfinite(c.join_lead_min_m) && c.join_lead_min_m > S(0);
}

/// What a successful planning produced besides the trajectory.
template <class S>
struct PlannedRoute {
  S route_start_s_m{};          ///< arc length where the route proper begins (after the kept part / approach / join leg)
  S join_s_m{};                 ///< arc length of the join point in the planned trajectory (0 without a join)
  Pose2<S> join_pose{};         ///< pose of the join point (the approach's start without a join)
  bool approach{false};         ///< a leg from the pose (or the join point) leads onto the route
  bool joined{false};           ///< planned as a join onto the current reference (TRACKING)
  std::int64_t duration_us{0};  ///< EcuApp duration: the path's time (constant speed), 0 with STOP_AT_END (GOAL_REACHED ends it)
};

/// Physical waypoint i of a route: (x, y) / 1000 m, heading / 10^4 rad.
template <class S>
Pose2<S> waypoint_pose(const route::WaypointRaw& w) {
  return Pose2<S>{S(w.x_mm) / S(1000), S(w.y_mm) / S(1000), S(static_cast<std::int32_t>(w.heading_1e4_rad)) / S(10000)};
}

/// The route's speed: its cruise speed capped by the lowest non-zero per-waypoint cap (the
/// profile has one cruise level per path), m/s.
template <class S>
S route_speed_m_s(const route::RouteRaw& r) {
  std::uint16_t v = r.speed_mm_s;
  for (std::size_t i = 0; i < r.n_waypoints && i < route::kMaxWaypoints; ++i) {
    const std::uint16_t cap = r.waypoints[i].speed_cap_mm_s;
    if (cap != 0 && cap < v) v = cap;
  }
  return S(static_cast<std::int32_t>(v)) / S(1000);
}

/// True if any waypoint is flagged REVERSE (the legs are then planned with CC-Reeds-Shepp).
constexpr bool has_reverse(const route::RouteRaw& r) {
  for (std::size_t i = 0; i < r.n_waypoints && i < route::kMaxWaypoints; ++i) {
    if ((r.waypoints[i].flags & route::kWaypointReverse) != 0U) return true;
  }
  return false;
}

/// The planner of routes into trajectories of type Traj (a trajectory::CcTrajectory<S, N, P>);
/// owns its scratch path (N segments), so planning allocates nothing.
template <class S, class Traj>
class RoutePlanner {
 public:
  static constexpr std::size_t kCapacity = Traj::capacity;
  using Path = planner::CcPath<S, kCapacity>;

  /// Stores the thresholds; InvalidArgument (unchanged) if not valid().
  Status configure(const RoutePlanConfig<S>& c) {
    if (!valid(c)) return Status::InvalidArgument;
    cfg_ = c;
    return Status::Ok;
  }
  /// The thresholds in use.
  const RoutePlanConfig<S>& config() const { return cfg_; }

  /// Plans route r into out as received, or (engage from anywhere, pose given and off the first
  /// waypoint) with a CC-Dubins approach from *pose. Accepted, or Infeasible (a waypoint count
  /// outside [2, 16], limits refused, waypoints not connectable, over capacity, trajectory not
  /// buildable); out is then unbuilt. Cost: one planner query per leg plus the build.
  route::RouteResult plan(const route::RouteRaw& r, const Pose2<S>* pose, Traj& out, PlannedRoute<S>& info) {
    info = PlannedRoute<S>{};
    if (!waypoint_count_ok(r) || !configure_planners(r)) return fail(out);
    Pose2<S> wps[route::kMaxWaypoints + 1];
    std::size_t n = 0;
    const Pose2<S> first = waypoint_pose<S>(r.waypoints[0]);
    if (pose != nullptr && cfg_.engage_from_anywhere && !on_pose(*pose, first)) {
      wps[n++] = *pose;
      info.approach = true;
      info.join_pose = *pose;
    }
    for (std::size_t i = 0; i < r.n_waypoints; ++i) wps[n++] = waypoint_pose<S>(r.waypoints[i]);
    path_.clear();
    if (plan_legs(r, wps, n, info.approach) != Status::Ok) return fail(out);
    info.route_start_s_m = info.approach ? approach_length_ : S(0);
    return build(r, out, info);
  }

  /// Plans route r as a join onto cur while TRACKING, cut at cur's time t_cut_s (the new
  /// trajectory's t = 0 is t_cut_s of cur): see the file comment. Accepted, or Infeasible
  /// (a waypoint count outside [2, 16], cur not built or profiled, r profiled or of another
  /// speed, no waypoint ahead, planning failed); out is then unbuilt. Cost: O(segments of cur)
  /// plus plan().
  route::RouteResult plan_join(const Traj& cur, S t_cut_s, const route::RouteRaw& r, Traj& out, PlannedRoute<S>& info) {
    info = PlannedRoute<S>{};
    if (!waypoint_count_ok(r)) return fail(out);
    if (!cur.ready() || cur.profiled() || (r.flags & route::kFlagProfile) != 0U || has_reverse(r)) return fail(out);
    const S v = cur.speed_m_s();
    if (!(m::abs(route_speed_m_s<S>(r) - v) <= c<S>(0.0015))) return fail(out);
    if (!configure_planners(r)) return fail(out);
    trajectory::TrajectorySample<S> smp;
    if (cur.sample(t_cut_s, smp) != Status::Ok) return fail(out);
    path_.clear();
    const S lead_m = m::max(cfg_.join_lead_min_m, v * cfg_.join_lead_s);
    if (keep_until_join(cur, smp, smp.s_m + lead_m) != Status::Ok) return fail(out);
    const Pose2<S> join = planner::end_pose(path_[path_.size() - 1]);
    info.join_s_m = path_.length_m();
    info.join_pose = join;
    info.joined = true;
    // The first waypoint ahead of the join point (the goal at the latest) is where the route is joined.
    std::size_t k = 0;
    const S cj = m::cos(join.psi_rad);
    const S sj = m::sin(join.psi_rad);
    while (k + 1 < r.n_waypoints) {
      const Pose2<S> w = waypoint_pose<S>(r.waypoints[k]);
      if ((w.x_m - join.x_m) * cj + (w.y_m - join.y_m) * sj > S(0)) break;
      ++k;
    }
    Pose2<S> wps[route::kMaxWaypoints + 1];
    std::size_t n = 0;
    wps[n++] = join;
    for (std::size_t i = k; i < r.n_waypoints; ++i) wps[n++] = waypoint_pose<S>(r.waypoints[i]);
    info.approach = true;
    if (plan_legs(r, wps, n, true) != Status::Ok) return fail(out);
    info.route_start_s_m = info.join_s_m + approach_length_;
    return build(r, out, info);
  }

  /// True if pose is on route start w: within on_start_max_m and on_start_max_rad (no approach needed).
  bool on_pose(const Pose2<S>& pose, const Pose2<S>& w) const {
    return m::hypot(pose.x_m - w.x_m, pose.y_m - w.y_m) <= cfg_.on_start_max_m &&
           m::abs(m::wrap_pi(pose.psi_rad - w.psi_rad)) <= cfg_.on_start_max_rad;
  }

 private:
  /// Leaves out unbuilt (an empty path is refused by build) and reports INFEASIBLE.
  // The waypoint loops index r.waypoints by r.n_waypoints: a RouteRaw that did not pass
  // route::check_ranges (more than 16) would read and write past the arrays.
  static bool waypoint_count_ok(const route::RouteRaw& r) {
    return r.n_waypoints >= route::kMinWaypoints && r.n_waypoints <= route::kMaxWaypoints;
  }
  route::RouteResult fail(Traj& out) {
    path_.clear();
    (void)out.build(path_, S(1));
    return route::RouteResult::Infeasible;
  }

  bool configure_planners(const route::RouteRaw& r) {
    planner::CcLimits<S> lim;
    lim.kappa_max_per_m = S(static_cast<std::int32_t>(r.kappa_max_1e6_per_m)) / S(1000000);
    lim.sigma_max_per_m2 = S(static_cast<std::int32_t>(r.sigma_max_1e6_per_m2)) / S(1000000);
    return dubins_.configure(lim) == Status::Ok && rs_.configure(lim) == Status::Ok;
  }

  /// Appends the legs through wps[0..n) to path_ (CC-Dubins; CC-Reeds-Shepp for the route's own
  /// legs if a waypoint is REVERSE; the approach leg wps[0] -> wps[1] is always forward CC-Dubins).
  Status plan_legs(const route::RouteRaw& r, const Pose2<S>* wps, std::size_t n, bool approach) {
    const bool rs = has_reverse(r);
    approach_length_ = S(0);
    const Status st = planner::plan_waypoint_legs_by<S>(
        [&](std::size_t i, const Pose2<S>& a, const Pose2<S>& b, Path& o) {
          const std::size_t n0 = o.size();
          const Status s = (rs && !(approach && i == 0)) ? rs_.plan(a, b, o) : dubins_.plan(a, b, o);
          if (approach && i == 0 && s == Status::Ok) {
            for (std::size_t j = n0; j < o.size(); ++j) approach_length_ += o[j].length_m;
          }
          return s;
        },
        wps, n, legs_);
    if (st != Status::Ok) return st;
    return planner::append_path(legs_, path_);
  }

  /// The part of cur from the sample smp (the cut) to the first zero-curvature point at arc
  /// length >= s_min, into path_ (the first segment shortened to start at the cut).
  Status keep_until_join(const Traj& cur, const trajectory::TrajectorySample<S>& smp, S s_min) {
    const planner::CcPath<S, kCapacity>& a = cur.path();
    const Pose2<S> cut{smp.d.p_m(0), smp.d.p_m(1), smp.psi_rad};
    const S s_cut = smp.s_m;
    if (smp.phase == trajectory::TrajectoryPhase::RunOut) return push_line(cut, s_min - s_cut);
    std::size_t first = 0;
    if (smp.phase == trajectory::TrajectoryPhase::BeforeStart) {
      // The lead-in line before the path's start (kappa = 0 all along).
      if (s_min <= S(0)) return push_line(cut, s_min - s_cut);
      if (push_line(cut, -s_cut) != Status::Ok) return Status::CapacityExceeded;
    } else {
      first = smp.segment_index;
    }
    S s_k = S(0);
    for (std::size_t k = 0; k < first; ++k) s_k += a[k].length_m;
    const S tiny = c<S>(1e-9);
    for (std::size_t k = first; k < a.size(); ++k) {
      const planner::Segment<S>& seg = a[k];
      const S end_k = s_k + seg.length_m;
      const S from = m::max(s_k, s_cut);  // the cut is inside segment `first` (or before it)
      S join = S(-1);
      // (A turn starting at kappa = 0 follows a line or a turn ending at 0: those are found first.)
      if (seg.type == planner::SegmentType::Line && end_k >= s_min) {
        join = m::max(s_min, from);
      } else if (m::abs(planner::kappa_at(seg, seg.length_m)) <= tiny && end_k >= s_min) {
        join = end_k;
      }
      const S to = join >= S(0) ? join : end_k;
      if (to > from) {
        planner::Segment<S> piece = seg;
        if (from > s_k) {
          piece.start = planner::pose_at(seg, from - s_k);
          piece.kappa_start_per_m = planner::kappa_at(seg, from - s_k);
        }
        piece.length_m = to - from;
        if (path_.push(piece) != Status::Ok) return Status::CapacityExceeded;
      }
      if (join >= S(0)) return path_.empty() ? Status::InvalidArgument : Status::Ok;
      s_k = end_k;
    }
    // No zero-curvature point on the path past s_min: the run-out line after its end.
    const S len = cur.length_m();
    const Pose2<S> end = a.size() > 0 ? planner::end_pose(a[a.size() - 1]) : cut;
    const S from = m::max(len, s_cut);
    return push_line(from > len ? cut : end, m::max(s_min, from) - from);
  }

  Status push_line(const Pose2<S>& start, S length_m) {
    if (!(length_m > S(0))) return path_.empty() ? Status::InvalidArgument : Status::Ok;
    planner::Segment<S> l;
    l.type = planner::SegmentType::Line;
    l.start = start;
    l.length_m = length_m;
    return path_.push(l);
  }

  route::RouteResult build(const route::RouteRaw& r, Traj& out, PlannedRoute<S>& info) {
    const route::RouteLimits<S> lim = route::limits_of<S>(r);
    const S v = route_speed_m_s<S>(r);
    trajectory::ProfileLimits<S> pl;
    pl.speed_m_s = v;
    pl.v_start_m_s = m::min(lim.v_start_m_s, v);
    pl.accel_max_m_s2 = lim.accel_max_m_s2;
    pl.decel_max_m_s2 = lim.decel_max_m_s2;
    pl.jerk_max_m_s3 = lim.jerk_max_m_s3;
    pl.lat_accel_max_m_s2 = lim.lat_accel_max_m_s2;
    pl.stop_at_end = lim.stop_at_end;
    const Status st = lim.profile ? out.build(path_, pl) : out.build(path_, v);
    if (st != Status::Ok) return fail(out);
    info.duration_us = lim.stop_at_end ? 0 : m::us_from_seconds<S>(out.duration_s());
    return route::RouteResult::Accepted;
  }

  RoutePlanConfig<S> cfg_{};
  planner::CcPlanner<S> dubins_{};
  planner::CcRsPlanner<S> rs_{};
  Path path_{};  ///< the planned path (kept part + legs)
  Path legs_{};  ///< the legs of one planning
  S approach_length_{};
};

}  // namespace ecu
}  // namespace ztrack
