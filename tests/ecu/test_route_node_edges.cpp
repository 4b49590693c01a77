// Refusals and rare branches of the ECU's route channel (ecu/route_node.hpp) and of the route
// planner (ecu/route_plan.hpp), against a scripted ECU and authenticator (as test_route_units):
// each term of the planner thresholds' validity, routes the planners or the trajectory build
// refuse, the join's kept part over capacity or ending where the old path ends, the security
// fail-closed paths that must not hide a malformed message, swaps refused at the step boundary,
// every condition of the engage-from-anywhere trigger, a transmit without room, and the
// progress report when the active reference has no route part or cannot be sampled.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <vector>

#include "route_node_rig.hpp"  // last: includes CppUTest/TestHarness.h

using namespace ztrack;
using namespace route_rig;

namespace {


int rr(route::RouteResult r) { return static_cast<int>(r); }

const std::vector<Pose2<double>> kLine = {{0, 0, 0}, {50, 0, 0}};

/// A path of left arcs of curvature kappa (lengths given, 0 allowed) from the origin heading +x:
/// every joint and the end have non-zero curvature, so no zero-curvature join point lies on it.
template <std::size_t N>
planner::CcPath<double, N> arcs(double kappa, const std::vector<double>& lengths) {
  planner::CcPath<double, N> p;
  Pose2<double> at{0, 0, 0};
  for (const double len : lengths) {
    planner::Segment<double> s;
    s.type = planner::SegmentType::Arc;
    s.start = at;
    s.length_m = len;
    s.kappa_start_per_m = kappa;
    CHECK(p.push(s) == Status::Ok);
    at = planner::end_pose(s);
  }
  return p;
}

/// A straight segment of length_m from start.
planner::Segment<double> line_segment(const Pose2<double>& start, double length_m) {
  planner::Segment<double> s;
  s.type = planner::SegmentType::Line;
  s.start = start;
  s.length_m = length_m;
  return s;
}

/// A route planner with the default thresholds (join lead max(2 m, v x 1 s)).
std::unique_ptr<ecu::RoutePlanner<double, Traj>> default_planner() {
  auto pl = std::make_unique<ecu::RoutePlanner<double, Traj>>();
  CHECK(pl->configure(ecu::RoutePlanConfig<double>{}) == Status::Ok);
  return pl;
}

/// A join that keeps one straight piece: joined join_s_m after the cut at the pose `at` (heading
/// 0), the kept part a line of join_s_m starting at x = at.x_m - join_s_m.
void check_straight_join(const ecu::PlannedRoute<double>& info, const Traj& out, double join_s_m,
                         const Pose2<double>& at) {
  CHECK(info.joined);
  DOUBLES_EQUAL(join_s_m, info.join_s_m, 1e-12);
  DOUBLES_EQUAL(at.x_m, info.join_pose.x_m, 1e-12);
  DOUBLES_EQUAL(at.y_m, info.join_pose.y_m, 1e-12);
  DOUBLES_EQUAL(at.psi_rad, info.join_pose.psi_rad, 1e-12);
  CHECK(out.path()[0].type == planner::SegmentType::Line);
  DOUBLES_EQUAL(join_s_m, out.path()[0].length_m, 1e-12);
  DOUBLES_EQUAL(at.x_m - join_s_m, out.path()[0].start.x_m, 1e-12);
}

/// Pose on the circle of radius 1/kappa (left, from the origin heading +x) after arc length s.
Pose2<double> on_circle(double kappa, double s) {
  const double r = 1.0 / kappa;
  return Pose2<double>{r * std::sin(kappa * s), r * (1.0 - std::cos(kappa * s)), kappa * s};
}

}  // namespace

TEST_GROUP(RouteNodeEdges){};

// valid(RoutePlanConfig): each of the eight terms refuses on its own (NaN, inf, out of range), the
// bounds themselves as documented (> 0, join_lead_s >= 0), and a refused configure keeps the old one.
TEST(RouteNodeEdges, EveryTermOfThePlanConfigValidity) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  using C = ecu::RoutePlanConfig<double>;
  CHECK(ecu::valid(C{}));
  for (const double bad : {nan, inf, -inf, 0.0, -1.0}) {
    C c;
    c.on_start_max_m = bad;
    CHECK(!ecu::valid(c));
    c = C{};
    c.on_start_max_rad = bad;
    CHECK(!ecu::valid(c));
    c = C{};
    c.join_lead_min_m = bad;
    CHECK(!ecu::valid(c));
  }
  for (const double bad : {nan, inf, -inf, -1e-12}) {
    C c;
    c.join_lead_s = bad;
    CHECK(!ecu::valid(c));
  }
  C tiny;
  tiny.on_start_max_m = 1e-12;
  tiny.on_start_max_rad = 1e-12;
  tiny.join_lead_min_m = 1e-12;
  tiny.join_lead_s = 0.0;
  CHECK(ecu::valid(tiny));
  ecu::RoutePlanner<double, Traj> pl;
  C mine;
  mine.on_start_max_m = 0.25;
  CHECK(pl.configure(mine) == Status::Ok);
  C bad;
  bad.join_lead_min_m = nan;
  bad.on_start_max_m = 3.0;
  CHECK(pl.configure(bad) == Status::InvalidArgument);
  DOUBLES_EQUAL(0.25, pl.config().on_start_max_m, 0.0);  // unchanged
  // the node refuses the same parameters and stays unconfigured (inert)
  FakeAuth auth;
  MemStore store;
  auto node = std::make_unique<Node>();
  ecu::RouteNodeConfig<double> nc;
  nc.plan.join_lead_s = nan;
  CHECK(node->configure(nc, auth, store) == Status::InvalidArgument);
  const std::vector<std::uint8_t> m = encode(make_route(3, kLine), 1);
  node->submit(m.data(), m.size(), 0);
  CHECK_EQUAL(0U, node->statistics().messages);
  CHECK(!node->work_pending());
}

// route_speed_m_s / has_reverse read at most the 16 waypoints of the array even when
// n_waypoints says more (an unverified RouteRaw): the cap and the flag of waypoint 15 count.
TEST(RouteNodeEdges, SpeedCapAndReverseScanStopAtTheWaypointArray) {
  route::RouteRaw r{};
  r.speed_mm_s = 5000;
  r.n_waypoints = 255;
  CHECK(!ecu::has_reverse(r));
  DOUBLES_EQUAL(5.0, ecu::route_speed_m_s<double>(r), 1e-15);
  r.waypoints[15].speed_cap_mm_s = 1250;  // the last one in the array
  r.waypoints[14].speed_cap_mm_s = 6000;  // above the cruise speed: no effect
  DOUBLES_EQUAL(1.25, ecu::route_speed_m_s<double>(r), 1e-15);
  r.waypoints[15].flags = route::kWaypointReverse;
  CHECK(ecu::has_reverse(r));
  r.n_waypoints = 15;  // waypoint 15 no longer belongs to the route
  CHECK(!ecu::has_reverse(r));
  DOUBLES_EQUAL(5.0, ecu::route_speed_m_s<double>(r), 1e-15);
}

// Limits the CC planners refuse (kappa_max 0), a zero cruise speed and a profile with a zero
// acceleration (the trajectory build refuses) are INFEASIBLE, plan() and plan_join() alike,
// and leave the output unbuilt.
TEST(RouteNodeEdges, PlannerAndBuildRefusalsAreInfeasible) {
  auto pl = default_planner();
  auto cur = std::make_unique<Traj>();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan(make_route(1, kLine), nullptr, *cur, info) == route::RouteResult::Accepted);
  CHECK(pl->plan(make_route(1, kLine), nullptr, *out, info) == route::RouteResult::Accepted);
  route::RouteRaw k0 = make_route(2, {{10, 0, 0}, {80, 0, 0}});
  k0.kappa_max_1e6_per_m = 0;
  CHECK(pl->plan(k0, nullptr, *out, info) == route::RouteResult::Infeasible);
  CHECK(!out->ready());
  CHECK(!info.approach);
  CHECK(pl->plan(make_route(1, kLine), nullptr, *out, info) == route::RouteResult::Accepted);
  CHECK(pl->plan_join(*cur, 1.0, k0, *out, info) == route::RouteResult::Infeasible);  // same speed, bad limits
  CHECK(!out->ready());
  CHECK(!info.joined);
  // the same route with valid limits joins (the refusal above is the limits')
  CHECK(pl->plan_join(*cur, 1.0, make_route(2, {{10, 0, 0}, {80, 0, 0}}), *out, info) == route::RouteResult::Accepted);
  CHECK(info.joined);
  route::RouteRaw v0 = make_route(3, kLine);
  v0.speed_mm_s = 0;
  CHECK(pl->plan(v0, nullptr, *out, info) == route::RouteResult::Infeasible);
  CHECK(!out->ready());
  route::RouteRaw prof = make_route(4, kLine, 3.0);
  prof.flags = route::kFlagProfile;
  prof.accel_max_mm_s2 = 0;  // no acceleration: the profile cannot be built
  prof.decel_max_mm_s2 = prof.jerk_max_mm_s3 = prof.lat_accel_max_mm_s2 = 1000;
  prof.v_start_mm_s = 0;
  CHECK(pl->plan(prof, nullptr, *out, info) == route::RouteResult::Infeasible);
  CHECK(!out->ready());
  prof.accel_max_mm_s2 = 1000;
  CHECK(pl->plan(prof, nullptr, *out, info) == route::RouteResult::Accepted);
  CHECK(out->profiled());
}

// engage_from_anywhere off: plan() ignores a pose off the route's start (no approach, the path
// starts on waypoint 0 and is the 50 m line).
TEST(RouteNodeEdges, PlanWithoutEngageFromAnywhereIgnoresThePose) {
  ecu::RoutePlanConfig<double> c;
  c.engage_from_anywhere = false;
  auto pl = std::make_unique<ecu::RoutePlanner<double, Traj>>();
  CHECK(pl->configure(c) == Status::Ok);
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  const Pose2<double> pose{-10, 5, 1.0};
  CHECK(!pl->on_pose(pose, Pose2<double>{0, 0, 0}));
  CHECK(pl->plan(make_route(1, kLine), &pose, *out, info) == route::RouteResult::Accepted);
  CHECK(!info.approach);
  DOUBLES_EQUAL(0.0, info.route_start_s_m, 0.0);
  DOUBLES_EQUAL(0.0, out->path()[0].start.x_m, 1e-12);
  DOUBLES_EQUAL(0.0, out->path()[0].start.y_m, 1e-12);
  DOUBLES_EQUAL(50.0, out->length_m(), 1e-9);
}

// A reversing (profiled) route planned from a pose off its start: the approach leg is forward
// CC-Dubins from the pose, the route's own legs CC-Reeds-Shepp (a reverse segment follows), and
// the route proper begins exactly where the forward approach segments end.
TEST(RouteNodeEdges, ReverseRouteGetsAForwardApproach) {
  auto pl = default_planner();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  route::RouteRaw rv = make_route(2, {{0, 0, 0}, {-20, 0, 0}});
  rv.waypoints[1].flags = route::kWaypointReverse;
  rv.flags = route::kFlagProfile | route::kFlagStopAtEnd;
  rv.accel_max_mm_s2 = rv.decel_max_mm_s2 = rv.jerk_max_mm_s3 = rv.lat_accel_max_mm_s2 = 1000;
  const Pose2<double> pose{-10, 5, 1.0};
  CHECK(pl->plan(rv, &pose, *out, info) == route::RouteResult::Accepted);
  CHECK(info.approach);
  CHECK(out->profiled());
  DOUBLES_EQUAL(-10.0, out->path()[0].start.x_m, 1e-12);
  DOUBLES_EQUAL(5.0, out->path()[0].start.y_m, 1e-12);
  double s = 0.0;
  std::size_t k = 0;
  for (; k < out->size() && out->path()[k].direction == 1 && s < info.route_start_s_m - 1e-9; ++k) {
    s += out->path()[k].length_m;
  }
  DOUBLES_EQUAL(info.route_start_s_m, s, 1e-9);  // the approach is forward segments only
  CHECK(info.route_start_s_m >= std::hypot(10.0, 5.0));
  bool reverse_after = false;
  for (; k < out->size(); ++k) reverse_after = reverse_after || out->path()[k].direction == -1;
  CHECK(reverse_after);
}

// An approach leg longer than a 3-segment trajectory holds is INFEASIBLE (the route alone fits).
TEST(RouteNodeEdges, ApproachOverCapacityIsInfeasible) {
  auto pl = std::make_unique<ecu::RoutePlanner<double, Small>>();
  CHECK(pl->configure(ecu::RoutePlanConfig<double>{}) == Status::Ok);
  auto out = std::make_unique<Small>();
  ecu::PlannedRoute<double> info;
  const route::RouteRaw r = make_route(1, {{0, 0, 0}, {30, 0, 0}});
  CHECK(pl->plan(r, nullptr, *out, info) == route::RouteResult::Accepted);
  const Pose2<double> pose{-10, 5, 1.0};
  CHECK(pl->plan(r, &pose, *out, info) == route::RouteResult::Infeasible);
  CHECK(!out->ready());
}

// The join's kept part when no point of zero curvature lies on the current path (three arcs,
// one of zero length between them): cut at s = 1 m, the join is at the path's end (s = 15 m,
// 14 m after the cut, the run-out starts there with kappa 0), the kept pieces are 4, 5 and 5 m
// (the empty arc dropped) and the join leg starts at the circle's pose there.
TEST(RouteNodeEdges, JoinWithoutZeroCurvatureOnThePathIsAtItsEnd) {
  auto pl = default_planner();
  auto cur = std::make_unique<Traj>();
  auto out = std::make_unique<Traj>();
  const planner::CcPath<double, 64> p = arcs<64>(0.1, {5.0, 0.0, 5.0, 5.0});
  CHECK(cur->build(p, 5.0) == Status::Ok);
  ecu::PlannedRoute<double> info;
  const route::RouteRaw r = make_route(2, {{11, 40, 1.5708}, {11, 80, 1.5708}});
  CHECK(pl->plan_join(*cur, 0.2, r, *out, info) == route::RouteResult::Accepted);
  CHECK(info.joined);
  DOUBLES_EQUAL(14.0, info.join_s_m, 1e-9);
  const Pose2<double> e = on_circle(0.1, 15.0);
  DOUBLES_EQUAL(e.x_m, info.join_pose.x_m, 1e-9);
  DOUBLES_EQUAL(e.y_m, info.join_pose.y_m, 1e-9);
  DOUBLES_EQUAL(e.psi_rad, info.join_pose.psi_rad, 1e-9);
  DOUBLES_EQUAL(4.0, out->path()[0].length_m, 1e-9);
  DOUBLES_EQUAL(5.0, out->path()[1].length_m, 1e-9);
  DOUBLES_EQUAL(5.0, out->path()[2].length_m, 1e-9);
  const Pose2<double> c1 = on_circle(0.1, 1.0);
  DOUBLES_EQUAL(c1.x_m, out->path()[0].start.x_m, 1e-12);
  DOUBLES_EQUAL(c1.y_m, out->path()[0].start.y_m, 1e-12);
  DOUBLES_EQUAL(e.x_m, out->path()[3].start.x_m, 1e-9);
  DOUBLES_EQUAL(e.y_m, out->path()[3].start.y_m, 1e-9);
  CHECK(info.route_start_s_m > info.join_s_m);
  // cut before the path's start (t = -0.2 s, s = -1 m): the lead-in line, then the three arcs
  CHECK(pl->plan_join(*cur, -0.2, r, *out, info) == route::RouteResult::Accepted);
  DOUBLES_EQUAL(16.0, info.join_s_m, 1e-9);
  CHECK(out->path()[0].type == planner::SegmentType::Line);
  DOUBLES_EQUAL(1.0, out->path()[0].length_m, 1e-12);
}

// A join point exactly at the end of a line: a 10 m line then two left arcs (kappa 0.1, 5 m
// each) at 5 m/s, cut at 1 s (s = 5 m) with a lead of 5 m: s_min = 10 m is the line's end, which
// is a zero-curvature point at >= s_min, so the join is there, 5 m after the cut, at (10, 0, 0),
// and the kept part is the 5 m rest of the line (the boundary of route_plan.hpp:245; its `>`
// mutant is equivalent: the zero-curvature test of the next branch takes the same point).
TEST(RouteNodeEdges, JoinExactlyAtTheEndOfALine) {
  planner::CcPath<double, 64> p;
  CHECK(p.push(line_segment(Pose2<double>{0, 0, 0}, 10.0)) == Status::Ok);
  const planner::CcPath<double, 64> bend = arcs<64>(0.1, {5.0, 5.0});
  for (std::size_t i = 0; i < bend.size(); ++i) {
    planner::Segment<double> a = bend[i];
    a.start.x_m += 10.0;  // the arcs start at the line's end (10, 0, 0)
    CHECK(p.push(a) == Status::Ok);
  }
  auto cur = std::make_unique<Traj>();
  CHECK(cur->build(p, 5.0) == Status::Ok);
  auto pl = default_planner();  // lead max(2 m, 5 m/s x 1 s) = 5 m
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan_join(*cur, 1.0, make_route(2, {{30, 0, 0}, {60, 0, 0}}), *out, info) ==
        route::RouteResult::Accepted);
  check_straight_join(info, *out, 5.0, Pose2<double>{10, 0, 0});
}

// "Ahead of the join point" is the sign of the dot product with the join heading: on a 50 m line
// at 60 deg (5 m/s, cut at 1 s, join 10 m along it at (5, 5 sqrt 3)), a first waypoint at the
// join + (2, -1.5) m is behind it (2 cos 60 - 1.5 sin 60 = -0.30) and is skipped; the join leg
// goes straight to the second waypoint 30 m ahead on the same line, so the new path is the 5 m
// kept part and a 30 m leg, straight up to the wire's mm / 1e-4 rad grid (killed mutant
// route_plan.hpp:163 `*` -> `/`, which finds the first waypoint ahead, 2 / cos 60 - 1.3 = 2.7 > 0,
// and plans a detour to it).
TEST(RouteNodeEdges, WaypointBehindTheJoinIsSkippedAtAnyHeading) {
  const double psi = 1.0471975511965976;  // 60 deg
  planner::CcPath<double, 64> p;
  CHECK(p.push(line_segment(Pose2<double>{0, 0, psi}, 50.0)) == Status::Ok);
  auto cur = std::make_unique<Traj>();
  CHECK(cur->build(p, 5.0) == Status::Ok);
  auto pl = default_planner();
  const double jx = 10.0 * std::cos(psi), jy = 10.0 * std::sin(psi);
  const route::RouteRaw r =
      make_route(2, {{jx + 2.0, jy - 1.5, psi}, {jx + 30.0 * std::cos(psi), jy + 30.0 * std::sin(psi), psi}});
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan_join(*cur, 1.0, r, *out, info) == route::RouteResult::Accepted);
  DOUBLES_EQUAL(5.0, info.join_s_m, 1e-9);
  DOUBLES_EQUAL(jx, info.join_pose.x_m, 1e-9);
  DOUBLES_EQUAL(jy, info.join_pose.y_m, 1e-9);
  // the waypoints are encoded on the wire's grid: the leg is 30 m to within it (a detour to the
  // first waypoint, 2.5 m to the side at the same heading, is metres longer at kappa_max 0.2)
  DOUBLES_EQUAL(35.0, out->length_m(), 0.02);
}

// A join during the lead-in whose lead ends exactly at the path's start: arcs only (no zero
// curvature on the path), 5 m/s, cut at -1 s (s = -5 m on the lead-in line), lead 5 m: s_min = 0,
// the lead-in's end is the join, 5 m after the cut at the path's start (0, 0, 0), the kept part the
// 5 m lead-in line alone (killed mutant route_plan.hpp:231 `s_min <= 0` -> `< 0`, which would keep
// the arcs and join at the path's end, 20 m after the cut).
TEST(RouteNodeEdges, JoinAtTheEndOfTheLeadIn) {
  auto cur = std::make_unique<Traj>();
  CHECK(cur->build(arcs<64>(0.1, {5.0, 5.0, 5.0}), 5.0) == Status::Ok);
  auto pl = default_planner();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  const route::RouteRaw r = make_route(2, {{30, 0, 0}, {60, 0, 0}});
  CHECK(pl->plan_join(*cur, -1.0, r, *out, info) == route::RouteResult::Accepted);
  check_straight_join(info, *out, 5.0, Pose2<double>{0, 0, 0});
  // cut at -0.9 s (s = -4.5 m): s_min = 0.5 m is on the arcs, which have no zero-curvature point,
  // so the join is at the path's end, 19.5 m after the cut (a lead-in-only join would be 5 m;
  // mutant route_plan.hpp:231 `s_min <= 0` -> `s_min <= 1`)
  CHECK(pl->plan_join(*cur, -0.9, r, *out, info) == route::RouteResult::Accepted);
  DOUBLES_EQUAL(19.5, info.join_s_m, 1e-9);
  DOUBLES_EQUAL(4.5, out->path()[0].length_m, 1e-9);
}

// The same kept parts in a 3-segment trajectory do not fit: the lead-in line + three arcs
// (cut before the start), or three arcs + the run-out line (a lead of 20 m past the path's
// 15 m): INFEASIBLE, the output unbuilt.
TEST(RouteNodeEdges, JoinKeptPartOverCapacityIsInfeasible) {
  auto cur = std::make_unique<Small>();
  auto out = std::make_unique<Small>();
  CHECK(cur->build(arcs<3>(0.1, {5.0, 5.0, 5.0}), 5.0) == Status::Ok);
  const route::RouteRaw r = make_route(2, {{11, 40, 1.5708}, {11, 80, 1.5708}});
  ecu::PlannedRoute<double> info;
  auto pl = std::make_unique<ecu::RoutePlanner<double, Small>>();
  CHECK(pl->configure(ecu::RoutePlanConfig<double>{}) == Status::Ok);
  CHECK(pl->plan_join(*cur, -0.2, r, *out, info) == route::RouteResult::Infeasible);
  CHECK(!out->ready());
  CHECK(!info.joined);
  ecu::RoutePlanConfig<double> far;
  far.join_lead_s = 4.0;  // 20 m at 5 m/s
  CHECK(pl->configure(far) == Status::Ok);
  CHECK(pl->plan_join(*cur, 0.2, r, *out, info) == route::RouteResult::Infeasible);
  CHECK(!out->ready());
  // in a 64-segment trajectory the far join fits: on the run-out, 20 m after the cut
  auto cur64 = std::make_unique<Traj>();
  auto out64 = std::make_unique<Traj>();
  CHECK(cur64->build(arcs<64>(0.1, {5.0, 5.0, 5.0}), 5.0) == Status::Ok);
  auto pl64 = std::make_unique<ecu::RoutePlanner<double, Traj>>();
  CHECK(pl64->configure(far) == Status::Ok);
  const route::RouteRaw r64 = make_route(2, {{9, 40, 1.5708}, {9, 80, 1.5708}});
  CHECK(pl64->plan_join(*cur64, 0.2, r64, *out64, info) == route::RouteResult::Accepted);
  DOUBLES_EQUAL(20.0, info.join_s_m, 1e-9);
  CHECK(out64->path()[3].type == planner::SegmentType::Line);
  DOUBLES_EQUAL(6.0, out64->path()[3].length_m, 1e-9);
}

// Without a readable freshness store, authentic routes are SECURITY_UNAVAILABLE, replayed ones
// included (counter 0 <= 0); a message that fails its CRC keeps its own code (BAD_CRC); nothing
// is loaded or stored.
TEST(RouteNodeEdges, SecurityUnavailableDoesNotHideMalformedMessages) {
  Rig r;
  r.store.provisioned = false;
  CHECK(r.node->configure(ecu::RouteNodeConfig<double>{}, r.auth, r.store) == Status::Ok);
  CHECK(!r.node->security_available());
  r.send(encode(make_route(3, kLine), 0));  // counter 0: a replay of the (unreadable) last one
  r.period();
  r.period();
  CHECK_EQUAL(rr(route::RouteResult::SecurityUnavailable), rr(r.last_answer()));
  std::vector<std::uint8_t> m = encode(make_route(4, kLine), 5);
  m[30] ^= 0x01;
  r.send(m);
  r.period();
  r.period();
  CHECK_EQUAL(rr(route::RouteResult::BadCrc), rr(r.last_answer()));
  CHECK_EQUAL(4, r.node->last_route_id());
  r.auth.verdict = Status::CorruptInput;
  r.send(encode(make_route(5, kLine), 6));
  r.period();
  r.period();
  CHECK_EQUAL(rr(route::RouteResult::AuthFailed), rr(r.last_answer()));
  CHECK_EQUAL(0, r.app.loads);
  CHECK_EQUAL(0U, r.store.stores);
  CHECK_EQUAL(3U, r.node->statistics().rejected);
}

// A route that arrives while TRACKING with no reference at all (adopt(nullptr)): planned as from
// rest, but its swap needs a join on the same engagement before the join point (s = 0, already
// passed): BUSY, nothing loaded or joined, its counter used up.
TEST(RouteNodeEdges, TrackingWithoutAReferenceCannotJoin) {
  Rig r;
  r.app.st = ecu::SupervisorState::Tracking;
  r.period();
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK_EQUAL(rr(route::RouteResult::Busy), rr(r.last_answer()));
  CHECK_EQUAL(3, r.node->last_route_id());
  CHECK_EQUAL(0, r.app.loads);
  CHECK_EQUAL(0, r.app.joins);
  CHECK_EQUAL(0, r.node->active_route_id());
  CHECK(r.node->active() == nullptr);
  CHECK_EQUAL(1U, r.store.value);
  CHECK_EQUAL(1U, r.node->last_freshness());
}

// The swap re-checks the state: a join planned while TRACKING finds the ECU READY at the boundary
// (neither joined nor loaded: BUSY); a route planned in READY finds it in SAFE_STOP (not loaded: BUSY).
TEST(RouteNodeEdges, SwapRefusedWhenTheStateChangedBeforeTheBoundary) {
  Rig r;
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK_EQUAL(rr(route::RouteResult::Accepted), rr(r.last_answer()));
  CHECK_EQUAL(1, r.app.loads);
  r.app.st = ecu::SupervisorState::Tracking;
  r.app.t0 = r.t;
  r.period();
  r.send(encode(make_route(5, {{20, 0, 0}, {80, 0, 0}}), 2));
  (void)r.node->plan_pending();
  r.app.st = ecu::SupervisorState::Ready;  // disengaged meanwhile
  r.period(false);
  CHECK_EQUAL(rr(route::RouteResult::Busy), rr(r.last_answer()));
  CHECK_EQUAL(5, r.node->last_route_id());
  CHECK_EQUAL(0, r.app.joins);
  CHECK_EQUAL(1, r.app.loads);
  CHECK_EQUAL(3, r.node->active_route_id());
  r.send(encode(make_route(6, kLine), 3));
  (void)r.node->plan_pending();
  r.app.st = ecu::SupervisorState::SafeStop;
  r.period(false);
  CHECK_EQUAL(rr(route::RouteResult::Busy), rr(r.last_answer()));
  CHECK_EQUAL(6, r.node->last_route_id());
  CHECK_EQUAL(1, r.app.loads);
  CHECK_EQUAL(3, r.node->active_route_id());
  CHECK_EQUAL(3U, r.node->last_freshness());  // both counters used up
}

// Each condition of the engage-from-anywhere trigger (end_step) on its own: option off, TRACKING,
// pose stale, x / y / psi not finite, no route from the bus, a job pending, on the route's start;
// INIT and READY both trigger.
TEST(RouteNodeEdges, EveryConditionOfTheApproachTrigger) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  {  // no route from the bus (the adopted one is id 0): no approach
    Rig r;
    r.app.meas = FakeApp::Meas{-10, 5, 1.0};
    r.node->end_step(r.app, r.t);
    CHECK(!r.node->work_pending());
  }
  {  // the option off
    ecu::RouteNodeConfig<double> c;
    c.plan.engage_from_anywhere = false;
    Rig r(c);
    r.send(encode(make_route(3, kLine), 1));
    r.period();
    r.period();
    CHECK_EQUAL(3, r.node->active_route_id());
    r.app.meas = FakeApp::Meas{-10, 5, 1.0};
    r.node->end_step(r.app, r.t);
    CHECK(!r.node->work_pending());
  }
  Rig r;
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK_EQUAL(3, r.node->active_route_id());
  r.node->end_step(r.app, r.t);  // on the route's start
  CHECK(!r.node->work_pending());
  const FakeApp::Meas off{-10, 5, 1.0};
  const FakeApp::Meas bad[3] = {{-10, nan, 1.0}, {-10, 5, inf}, {inf, 5, 1.0}};
  for (const FakeApp::Meas& b : bad) {
    r.app.meas = b;
    r.node->end_step(r.app, r.t);
    CHECK(!r.node->work_pending());
  }
  r.app.meas = off;
  r.app.diag.pose_fresh = false;
  r.node->end_step(r.app, r.t);
  CHECK(!r.node->work_pending());
  r.app.diag.pose_fresh = true;
  r.app.st = ecu::SupervisorState::Tracking;
  r.node->end_step(r.app, r.t);
  CHECK(!r.node->work_pending());
  r.app.st = ecu::SupervisorState::Fault;
  r.node->end_step(r.app, r.t);
  CHECK(!r.node->work_pending());
  // a message pending (submitted from the start pose): the trigger waits, the message is not lost
  r.app.st = ecu::SupervisorState::Ready;
  r.app.meas = FakeApp::Meas{0, 0, 0};
  r.node->end_step(r.app, r.t);
  r.send(encode(make_route(4, kLine), 2));
  r.app.meas = off;
  r.node->end_step(r.app, r.t);  // Submitted
  (void)r.node->plan_pending();
  r.node->end_step(r.app, r.t);  // Done
  CHECK(!r.node->work_pending());
  r.t += 10000;
  r.node->begin_step(r.app, r.t);
  can::Frame tx[Node::kMaxTxPerStep];
  (void)r.node->transmit(r.t, tx, Node::kMaxTxPerStep);
  CHECK_EQUAL(rr(route::RouteResult::Accepted), rr(r.last_answer()));
  CHECK_EQUAL(4, r.node->active_route_id());
  CHECK(!r.node->active_plan().approach);
  CHECK_EQUAL(0U, r.node->statistics().approaches);
  // now idle, READY and off the start: the approach is posted
  r.node->end_step(r.app, r.t);
  CHECK(r.node->work_pending());
  // INIT triggers too (a fresh rig)
  Rig i;
  i.send(encode(make_route(3, kLine), 1));
  i.period();
  i.period();
  i.app.st = ecu::SupervisorState::Init;
  i.app.meas = off;
  i.node->end_step(i.app, i.t);
  CHECK(i.node->work_pending());
}

// An approach whose swap the ECU refuses is remembered: no new attempt from the same pose (within
// the on-start tolerance of it), a new attempt from a pose off it, and once the ECU loads again
// the approach from a new pose is applied.
TEST(RouteNodeEdges, RefusedApproachIsNotRetriedFromTheSamePose) {
  Rig r;
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK_EQUAL(1, r.app.loads);
  r.app.load_result = Status::NotReady;
  r.app.meas = FakeApp::Meas{-10, 5, 1.0};
  r.period();  // posted and planned
  r.period();  // swap refused
  CHECK_EQUAL(2, r.app.loads);
  CHECK_EQUAL(0U, r.node->statistics().approaches);
  CHECK_EQUAL(3, r.node->active_route_id());
  r.app.meas = FakeApp::Meas{-10.2, 5.1, 1.05};  // within 0.5 m / 0.1 rad of the attempt
  for (int k = 0; k < 5; ++k) r.period();
  CHECK_EQUAL(2, r.app.loads);
  CHECK(!r.node->work_pending());
  r.app.meas = FakeApp::Meas{-20, 5, 1.0};  // off the attempt: a new one
  r.period();
  r.period();
  CHECK_EQUAL(3, r.app.loads);
  r.app.load_result = Status::Ok;
  for (int k = 0; k < 3; ++k) r.period();  // still on that (refused) attempt: nothing
  CHECK_EQUAL(3, r.app.loads);
  r.app.meas = FakeApp::Meas{-20, 15, 0.0};
  r.period();
  r.period();
  CHECK_EQUAL(4, r.app.loads);
  CHECK_EQUAL(1U, r.node->statistics().approaches);
  CHECK(r.node->active_plan().approach);
  DOUBLES_EQUAL(-20.0, r.node->active()->path()[0].start.x_m, 1e-12);
  DOUBLES_EQUAL(15.0, r.node->active()->path()[0].start.y_m, 1e-12);
  CHECK_EQUAL(3, r.node->active_route_id());  // an approach keeps the route id
  CHECK_EQUAL(0U, r.node->statistics().rejected);  // approaches are never answered
}

// transmit() without room writes nothing and consumes nothing: the queued answer and the first
// periodic status go out at the next call with room (answer first, then the periodic one).
TEST(RouteNodeEdges, TransmitWithoutRoomKeepsEverything) {
  Rig r;
  r.node->report_transport_error();
  can::Frame tx[Node::kMaxTxPerStep];
  CHECK_EQUAL(0U, r.node->transmit(0, tx, 0));
  CHECK_EQUAL(0U, r.node->statistics().status_frames);
  CHECK_EQUAL(0U, r.node->statistics().answers);
  CHECK_EQUAL(2U, r.node->transmit(0, tx, Node::kMaxTxPerStep));
  CHECK_EQUAL(1U, r.node->statistics().answers);
  CHECK_EQUAL(2U, r.node->statistics().status_frames);
  using Rs = can::gen::RouteStatus<double>;
  CHECK_EQUAL(rr(route::RouteResult::TransportError),
              static_cast<int>(can::decode_raw(Rs::kRouteResult, tx[0].data).value));
  CHECK_EQUAL(0U, static_cast<unsigned>(can::alive_counter(tx[0])));
  CHECK_EQUAL(1U, static_cast<unsigned>(can::alive_counter(tx[1])));
  CHECK_EQUAL(0U, r.node->transmit(50000, tx, Node::kMaxTxPerStep));   // next periodic at 100 ms
  CHECK_EQUAL(1U, r.node->transmit(100000, tx, Node::kMaxTxPerStep));
}

// A flow control due (a first frame received) and no room: transmit(cap = 0) writes nothing and
// the flow control stays pending; with room it goes out first (killed mutant route_node.hpp:216
// `n < cap` -> `n <= cap`, which wrote tx[0] past a capacity of 0).
TEST(RouteNodeEdges, FlowControlWaitsForRoom) {
  Rig r;
  const std::vector<std::uint8_t> m = encode(make_route(3, kLine), 1);
  isotp::Sender<512> sender;
  start_route_sender(sender, m, r.t);
  can::Frame ff;
  CHECK(sender.next_frame(r.t, ff));
  CHECK(r.node->on_frame(ff, r.t));  // FF: a flow control is due
  can::Frame tx[Node::kMaxTxPerStep + 1];
  tx[0].id = 0x7FF;  // a marker the node must not overwrite
  CHECK_EQUAL(0U, r.node->transmit(r.t, tx, 0));
  CHECK_EQUAL(0x7FFU, tx[0].id);
  const std::size_t n = r.node->transmit(r.t, tx, Node::kMaxTxPerStep);
  CHECK(n >= 1);
  CHECK_EQUAL(ecu::kRouteFlowControlId, tx[0].id);
  CHECK_EQUAL(0x30, tx[0].data[0]);  // FC.CTS
  CHECK(sender.on_frame(tx[0], r.t));
}

// A TRANSPORT_ERROR answer names no route: its ROUTE_STATUS carries ROUTE_ID 0 (the reception was
// abandoned before a route id could be read; killed mutant route_node.hpp:183 id 0 -> 1).
TEST(RouteNodeEdges, TransportErrorAnswerHasRouteIdZero) {
  Rig r;
  r.node->report_transport_error();
  can::Frame tx[Node::kMaxTxPerStep];
  CHECK(r.node->transmit(0, tx, Node::kMaxTxPerStep) >= 1U);
  using Rs = can::gen::RouteStatus<double>;
  CHECK_EQUAL(rr(route::RouteResult::TransportError),
              static_cast<int>(can::decode_raw(Rs::kRouteResult, tx[0].data).value));
  CHECK_EQUAL(0, static_cast<int>(can::decode_raw(Rs::kRouteId, tx[0].data).value));
}

// The route speed is the cruise speed capped by every waypoint's cap, the first one included:
// a cap of 3 m/s on waypoint 0 alone gives 3 m/s (killed mutant route_plan.hpp:82 `i = 0` -> 1).
TEST(RouteNodeEdges, FirstWaypointSpeedCapCounts) {
  route::RouteRaw r = make_route(2, kLine);
  DOUBLES_EQUAL(5.0, ecu::route_speed_m_s<double>(r), 1e-15);
  r.waypoints[0].speed_cap_mm_s = 3000;
  DOUBLES_EQUAL(3.0, ecu::route_speed_m_s<double>(r), 1e-15);
}

// Progress while TRACKING, sampled when a ROUTE_STATUS goes out (an answer forces one): 20 of 200
// after 1 s of the 50 m line at 5 m/s; a reference that can no longer be sampled, or an adopted
// one without a route part (unbuilt, length 0), keeps the last value instead of 40 or a 0/0.
TEST(RouteNodeEdges, ProgressKeptWithoutASampleOrARoutePart) {
  Rig r;
  auto line = std::make_unique<Traj>();
  auto pl = default_planner();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan(make_route(1, kLine), nullptr, *line, info) == route::RouteResult::Accepted);
  r.node->adopt(line.get());
  r.app.st = ecu::SupervisorState::Tracking;
  r.app.t0 = 1000000;
  r.node->end_step(r.app, 1000000);
  can::Frame tx[Node::kMaxTxPerStep];
  r.node->report_transport_error();
  CHECK_EQUAL(2U, r.node->transmit(2000000, tx, Node::kMaxTxPerStep));  // the answer + the first periodic
  CHECK_EQUAL(20, r.node->progress_raw());
  using Rs = can::gen::RouteStatus<double>;
  CHECK_EQUAL(20, static_cast<int>(can::decode_raw(Rs::kRouteProgress, tx[0].data).value));
  planner::CcPath<double, 64> empty;
  CHECK(line->build(empty, 5.0) == Status::InvalidArgument);  // no longer sampleable
  r.node->report_transport_error();
  CHECK_EQUAL(1U, r.node->transmit(3000000, tx, Node::kMaxTxPerStep));
  CHECK_EQUAL(20, r.node->progress_raw());
  auto unbuilt = std::make_unique<Traj>();
  r.node->adopt(unbuilt.get());
  r.node->report_transport_error();
  CHECK_EQUAL(1U, r.node->transmit(3500000, tx, Node::kMaxTxPerStep));
  CHECK_EQUAL(20, r.node->progress_raw());
  // the control: a fresh line adopted at the same times reports 40 at 2 s
  auto line2 = std::make_unique<Traj>();
  CHECK(pl->plan(make_route(1, kLine), nullptr, *line2, info) == route::RouteResult::Accepted);
  r.node->adopt(line2.get());
  r.node->report_transport_error();
  CHECK_EQUAL(1U, r.node->transmit(3000000, tx, Node::kMaxTxPerStep));
  CHECK_EQUAL(40, r.node->progress_raw());
}

// plan() given a pose that is not finite (the node never passes one; the planner must refuse it
// itself): the approach leg from it fails, INFEASIBLE, the output unbuilt.
TEST(RouteNodeEdges, ApproachFromANonFinitePoseIsInfeasible) {
  auto pl = default_planner();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Pose2<double>& p : {Pose2<double>{nan, 0, 0}, Pose2<double>{0, inf, 0}, Pose2<double>{0, 0, nan}}) {
    CHECK(pl->plan(make_route(1, kLine), nullptr, *out, info) == route::RouteResult::Accepted);
    CHECK(pl->plan(make_route(1, kLine), &p, *out, info) == route::RouteResult::Infeasible);
    CHECK(!out->ready());
  }
}

// A RouteRaw handed to the planner directly with a waypoint count outside [2, 16] (the node's
// verify_route refuses it first) is Infeasible in plan and plan_join, the output unbuilt; the
// loops would otherwise index past the 16 waypoints. Found by reading the gaps of this file.
TEST(RouteNodeEdges, WaypointCountOutsideTheArrayIsInfeasible) {
  auto pl = default_planner();
  auto cur = std::make_unique<Traj>();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan(make_route(1, kLine), nullptr, *cur, info) == route::RouteResult::Accepted);
  for (std::uint8_t n : {std::uint8_t{0}, std::uint8_t{1}, std::uint8_t{17}, std::uint8_t{255}}) {
    route::RouteRaw r = make_route(2, kLine);
    r.n_waypoints = n;
    CHECK(pl->plan(make_route(1, kLine), nullptr, *out, info) == route::RouteResult::Accepted);
    CHECK(pl->plan(r, nullptr, *out, info) == route::RouteResult::Infeasible);
    CHECK(!out->ready());
    CHECK(pl->plan_join(*cur, 1.0, r, *out, info) == route::RouteResult::Infeasible);
    CHECK(!out->ready());
  }
}

// The waypoint count's bounds are inclusive: the largest route (16 waypoints, 15 legs of 10 m on
// a line) and the smallest (2) are planned by plan and by plan_join, Accepted, the output built
// with the route's length (killed mutant route_plan.hpp:187 `<=` -> `<`).
TEST(RouteNodeEdges, WaypointCountBoundsAreInclusive) {
  auto pl = default_planner();
  auto cur = std::make_unique<Traj>();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan(make_route(1, kLine), nullptr, *cur, info) == route::RouteResult::Accepted);
  for (const std::size_t n : {std::size_t{2}, std::size_t{16}}) {
    std::vector<Pose2<double>> wps;
    for (std::size_t i = 0; i < n; ++i) wps.push_back(Pose2<double>{10.0 * static_cast<double>(i), 0, 0});
    const route::RouteRaw r = make_route(2, wps);
    LONGS_EQUAL(n, r.n_waypoints);
    CHECK(pl->plan(r, nullptr, *out, info) == route::RouteResult::Accepted);
    CHECK(out->ready());
    DOUBLES_EQUAL(10.0 * static_cast<double>(n - 1), out->length_m(), 1e-6);
    out = std::make_unique<Traj>();
    CHECK(pl->plan_join(*cur, 1.0, r, *out, info) == route::RouteResult::Accepted);
    CHECK(out->ready());
  }
  // 16 waypoints all ahead of the join point (x = 100 .. 250 m; the join is at 10 m on the 50 m
  // line): the join leg and all 16 fill the 17 poses plan_join holds (host-asan checks the bound).
  std::vector<Pose2<double>> far;
  for (int i = 0; i < 16; ++i) far.push_back(Pose2<double>{100.0 + 10.0 * i, 0, 0});
  out = std::make_unique<Traj>();
  CHECK(pl->plan_join(*cur, 1.0, make_route(3, far), *out, info) == route::RouteResult::Accepted);
  CHECK(info.joined);
  DOUBLES_EQUAL(10.0, info.join_pose.x_m, 1e-9);
  DOUBLES_EQUAL(250.0, planner::end_pose(out->path()[out->size() - 1]).x_m, 1e-9);
}

// Cuts far outside the current path (50 m line at 5 m/s): 1000 s before its start or after its
// end the kept part is the 5 m lead (a line on the lead-in / run-out, join_s_m = 5); at 1e17 s the
// 5 m lead vanishes in the rounding of s (ulp 64 m): no kept part, INFEASIBLE, the output unbuilt.
TEST(RouteNodeEdges, JoinWithACutFarBeforeOrAfterThePath) {
  auto pl = default_planner();
  auto cur = std::make_unique<Traj>();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan(make_route(1, kLine), nullptr, *cur, info) == route::RouteResult::Accepted);
  CHECK(pl->plan_join(*cur, -1000.0, make_route(2, {{-4990, 0, 0}, {-4900, 0, 0}}), *out, info) ==
        route::RouteResult::Accepted);
  DOUBLES_EQUAL(5.0, info.join_s_m, 1e-9);
  DOUBLES_EQUAL(-4995.0, info.join_pose.x_m, 1e-9);
  CHECK(pl->plan_join(*cur, 1000.0, make_route(2, {{5010, 0, 0}, {5100, 0, 0}}), *out, info) ==
        route::RouteResult::Accepted);
  DOUBLES_EQUAL(5.0, info.join_s_m, 1e-9);
  DOUBLES_EQUAL(5005.0, info.join_pose.x_m, 1e-9);
  CHECK(pl->plan_join(*cur, -1e17, make_route(2, {{-4990, 0, 0}, {-4900, 0, 0}}), *out, info) ==
        route::RouteResult::Infeasible);
  CHECK(!out->ready());
  CHECK(!info.joined);
  CHECK(pl->plan_join(*cur, 1e17, make_route(2, {{5010, 0, 0}, {5100, 0, 0}}), *out, info) ==
        route::RouteResult::Infeasible);
  CHECK(!out->ready());
}

// A route whose two waypoints coincide, received off its start: the trajectory is the approach
// alone (the route part has length 0, route_start_s_m == length). Its progress is not computed
// (0 / 0): it stays 0 on the approach and after its end, where a division would report 200.
TEST(RouteNodeEdges, ApproachOnlyRouteHasNoProgress) {
  Rig r;
  r.app.meas = FakeApp::Meas{-10, 5, 1.0};
  r.period();
  r.send(encode(make_route(3, {{0, 0, 0}, {0, 0, 0}}), 1));
  r.period();
  r.period();
  CHECK_EQUAL(rr(route::RouteResult::Accepted), rr(r.last_answer()));
  CHECK(r.node->active_plan().approach);
  DOUBLES_EQUAL(r.node->active()->length_m(), r.node->active_plan().route_start_s_m, 0.0);
  CHECK(r.node->active()->length_m() > std::hypot(10.0, 5.0));
  r.app.st = ecu::SupervisorState::Tracking;
  r.app.t0 = r.t;
  r.node->end_step(r.app, r.t);
  can::Frame tx[Node::kMaxTxPerStep];
  for (const std::int64_t dt : {1000000, 100000000}) {  // on the approach, long after its end
    r.node->report_transport_error();
    CHECK(r.node->transmit(r.t + dt, tx, Node::kMaxTxPerStep) >= 1U);
    CHECK_EQUAL(0, r.node->progress_raw());
  }
}

// Not tested (reported): plan_join at a cut of -denorm_min s on a reference slower than 0.5 m/s
// gives s_cut = -0.0, the lead-in push of route_plan.hpp line 225 gets length 0 and the join is
// INFEASIBLE, where a cut at 0 s or -1e-300 s is ACCEPTED (join_s_m 2). Expected ACCEPTED with
// join_s_m == 2 for make_route(2, {{10,0,0},{80,0,0}}, 0.4) on the 50 m line at 0.4 m/s. Not
// reachable from RouteNode (its cut is a whole number of microseconds).

// A join point exactly at the end of a turn that is followed at once by another turn (the joint
// of two CC turns at kappa = 0, as in a CC-Dubins LRL / RLR word): a 6 m line, a left S-bend of
// two 2 m clothoids (kappa 0 -> 0.1 -> 0, sharpness +-0.05: 0.05 x 2 = 0.1 exactly), a right one
// of the same shape and a 10 m line, at 5 m/s; cut at 1 s (s = 5 m), lead 5 m: s_min = 10 m is
// the left bend's end (6 + 2 + 2, exact), a zero-curvature point at >= s_min, so the join is
// there, 5 m after the cut, and the kept part is the last 1 m of the line and the two left
// clothoids (killed mutant route_plan.hpp:247 `end_k >= s_min` -> `>`, which goes on through the
// right bend, whose start has kappa 0 but which is no join point, and joins at its end, 9 m after
// the cut). The join leg leads onto the route, so the plan is an approach (killed mutant
// route_plan.hpp:170 `info.approach = true` -> false).
TEST(RouteNodeEdges, JoinExactlyAtTheEndOfATurnBeforeAnotherTurn) {
  planner::CcPath<double, 64> p;
  CHECK(p.push(line_segment(Pose2<double>{0, 0, 0}, 6.0)) == Status::Ok);
  const double kappa0[4] = {0.0, 0.1, 0.0, -0.1};
  const double sigma[4] = {0.05, -0.05, -0.05, 0.05};
  for (int i = 0; i < 4; ++i) {
    planner::Segment<double> c;
    c.type = planner::SegmentType::Clothoid;
    c.start = planner::end_pose(p[p.size() - 1]);
    c.length_m = 2.0;
    c.kappa_start_per_m = kappa0[i];
    c.sigma_per_m2 = sigma[i];
    CHECK(p.push(c) == Status::Ok);
  }
  DOUBLES_EQUAL(0.0, planner::kappa_at(p[2], 2.0), 0.0);  // the left bend ends at kappa 0 exactly
  CHECK(p.push(line_segment(planner::end_pose(p[p.size() - 1]), 10.0)) == Status::Ok);
  auto cur = std::make_unique<Traj>();
  CHECK(cur->build(p, 5.0) == Status::Ok);
  auto pl = default_planner();  // lead max(2 m, 5 m/s x 1 s) = 5 m
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan_join(*cur, 1.0, make_route(2, {{40, 0, 0}, {60, 0, 0}}), *out, info) ==
        route::RouteResult::Accepted);
  CHECK(info.joined);
  CHECK(info.approach);
  DOUBLES_EQUAL(5.0, info.join_s_m, 1e-12);
  const Pose2<double> e = planner::end_pose(p[2]);
  DOUBLES_EQUAL(e.x_m, info.join_pose.x_m, 1e-12);
  DOUBLES_EQUAL(e.y_m, info.join_pose.y_m, 1e-12);
  DOUBLES_EQUAL(e.psi_rad, info.join_pose.psi_rad, 1e-12);
  CHECK(out->path()[0].type == planner::SegmentType::Line);
  DOUBLES_EQUAL(1.0, out->path()[0].length_m, 1e-12);
  DOUBLES_EQUAL(5.0, out->path()[0].start.x_m, 1e-12);
  CHECK(out->path()[1].type == planner::SegmentType::Clothoid);
  CHECK(out->path()[2].type == planner::SegmentType::Clothoid);
  DOUBLES_EQUAL(0.1, out->path()[2].kappa_start_per_m, 1e-12);
  CHECK(info.route_start_s_m > info.join_s_m);
}

// The route's curvature limit is kappa_max_1e6_per_m / 10^6: a U-turn route (0, 0, 0) ->
// (0, 20, pi) with kappa_max 200000 (0.2 1/m) and sigma_max 50000 (0.05 1/m^2) turns left twice
// by more than kappa^2 / sigma = 0.8 rad, so both turns are full CC turns: clothoids of length
// kappa / sigma = 4 m around an arc at exactly 0.2 1/m, and no segment is sharper (killed mutant
// route_plan.hpp:197 10^6 -> 999999: kappa_max 0.2000002, clothoids of 4.000004 m; and its sigma_max
// twin route_plan.hpp:198 10^6 -> 1000001: sigma_max 0.04999995, clothoids of 4.000004 m too).
TEST(RouteNodeEdges, PlannedTurnsReachExactlyTheRoutesKappaMax) {
  auto pl = default_planner();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  const route::RouteRaw r = make_route(2, {{0, 0, 0}, {0, 20, 3.1416}});
  LONGS_EQUAL(200000, r.kappa_max_1e6_per_m);
  LONGS_EQUAL(50000, r.sigma_max_1e6_per_m2);
  CHECK(pl->plan(r, nullptr, *out, info) == route::RouteResult::Accepted);
  int arcs_at_max = 0;
  int clothoids = 0;
  double sharpest = 0.0;
  for (std::size_t i = 0; i < out->size(); ++i) {
    const planner::Segment<double>& s = out->path()[i];
    sharpest = std::fmax(sharpest, std::fmax(std::fabs(s.kappa_start_per_m), std::fabs(planner::kappa_at(s, s.length_m))));
    if (s.type == planner::SegmentType::Arc && std::fabs(std::fabs(s.kappa_start_per_m) - 0.2) <= 1e-12) ++arcs_at_max;
    if (s.type == planner::SegmentType::Clothoid) {
      ++clothoids;
      DOUBLES_EQUAL(4.0, s.length_m, 1e-12);
    }
  }
  CHECK_EQUAL(2, arcs_at_max);
  CHECK_EQUAL(4, clothoids);
  DOUBLES_EQUAL(0.2, sharpest, 1e-12);
}

/// At each time at_us[i], an answer (report_transport_error) makes a ROUTE_STATUS go out and the
/// progress be sampled: checks progress_raw() and the frame's ROUTE_PROGRESS against expected[i].
static void expect_progress_at(Rig& r, const std::int64_t* at_us, const int* expected, int n) {
  using Rs = can::gen::RouteStatus<double>;
  can::Frame tx[Node::kMaxTxPerStep];
  for (int i = 0; i < n; ++i) {
    r.node->report_transport_error();
    CHECK(r.node->transmit(at_us[i], tx, Node::kMaxTxPerStep) >= 1U);
    CHECK_EQUAL(expected[i], r.node->progress_raw());
    CHECK_EQUAL(expected[i], static_cast<int>(can::decode_raw(Rs::kRouteProgress, tx[0].data).value));
  }
}

// Progress at the route's half and end (the 50 m line at 5 m/s adopted, TRACKING from 1 s):
// f = 25 / 50 at 6 s gives 0.5 x 200 = 100, f = 1 at 11 s and (clamped) at 31 s gives 200, the
// top of the 0.5 % scale, in ROUTE_PROGRESS as in progress_raw() (killed mutant
// route_node.hpp:325 200 -> 201: 101 and 201). At 31 s the constant-speed trajectory is in its
// run-out, s = 50 + 5 x 20 = 150 m, f = 3 before the clamp (killed mutant route_node.hpp:323
// clamp to [0, 2]: 400 counts, 144 in the uint8).
TEST(RouteNodeEdges, ProgressIsHalfTheScaleAtHalfAndTheTopAtTheEnd) {
  Rig r;
  auto line = std::make_unique<Traj>();
  auto pl = default_planner();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan(make_route(1, kLine), nullptr, *line, info) == route::RouteResult::Accepted);
  r.node->adopt(line.get());
  r.app.st = ecu::SupervisorState::Tracking;
  r.app.t0 = 1000000;
  r.node->end_step(r.app, 1000000);
  const std::int64_t at[3] = {6000000, 11000000, 31000000};
  const int expected[3] = {100, 200, 200};
  expect_progress_at(r, at, expected, 3);
}

// A node that was never configured, or whose configure() was refused, has accepted no route
// counter: last_freshness() is 0 (and security_available() false); a configure() that reads 7
// from the store then reports 7 (killed mutant route_node.hpp:409 last_freshness_{0} -> {1}).
TEST(RouteNodeEdges, UnconfiguredNodeHasAcceptedNoFreshness) {
  FakeAuth auth;
  MemStore store;
  store.value = 7;
  auto node = std::make_unique<Node>();
  CHECK_EQUAL(0U, node->last_freshness());
  CHECK(!node->security_available());
  ecu::RouteNodeConfig<double> bad;
  bad.status_period_us = 0;
  CHECK(node->configure(bad, auth, store) == Status::InvalidArgument);
  CHECK_EQUAL(0U, node->last_freshness());
  CHECK(!node->security_available());
  CHECK(node->configure(ecu::RouteNodeConfig<double>{}, auth, store) == Status::Ok);
  CHECK_EQUAL(7U, node->last_freshness());
  CHECK(node->security_available());
}

// A configure() whose store cannot be used (not provisioned: NotReady; or a value beyond 32 bits,
// 2^32) leaves no accepted counter: last_freshness() is 0 and security_available() false, even
// after an earlier configure() that read 7; the largest usable value, 2^32 - 1, is taken as it is
// (killed mutant route_node.hpp:105 `: 0U` -> `: 1U`, which reports 1 without security).
TEST(RouteNodeEdges, FreshnessIsZeroWhenTheStoreCannotBeUsed) {
  FakeAuth auth;
  MemStore store;
  store.value = 7;
  auto node = std::make_unique<Node>();
  CHECK(node->configure(ecu::RouteNodeConfig<double>{}, auth, store) == Status::Ok);
  CHECK_EQUAL(7U, node->last_freshness());
  CHECK(node->security_available());
  store.provisioned = false;  // load: NotReady
  CHECK(node->configure(ecu::RouteNodeConfig<double>{}, auth, store) == Status::Ok);
  CHECK(!node->security_available());
  CHECK_EQUAL(0U, node->last_freshness());
  store.provisioned = true;
  store.value = 0x100000000ULL;  // 2^32: beyond the 32-bit freshness value
  CHECK(node->configure(ecu::RouteNodeConfig<double>{}, auth, store) == Status::Ok);
  CHECK(!node->security_available());
  CHECK_EQUAL(0U, node->last_freshness());
  store.value = 0xFFFFFFFFULL;  // 2^32 - 1: usable
  CHECK(node->configure(ecu::RouteNodeConfig<double>{}, auth, store) == Status::Ok);
  CHECK(node->security_available());
  CHECK_EQUAL(0xFFFFFFFFU, node->last_freshness());
}

// A node never configured is inert (not only one whose configure() was refused, which the first
// test of this file checks): a submitted message is not counted nor queued for planning and
// transmit() writes no frame, not even the first periodic ROUTE_STATUS (killed mutant
// route_node.hpp:407 `configured_{false}` -> `{true}`, which posts the job and sends a status).
TEST(RouteNodeEdges, NeverConfiguredNodeIsInert) {
  auto node = std::make_unique<Node>();
  const std::vector<std::uint8_t> m = encode(make_route(3, kLine), 1);
  node->submit(m.data(), m.size(), 0);
  CHECK_EQUAL(0U, node->statistics().messages);
  CHECK(!node->work_pending());
  can::Frame tx[Node::kMaxTxPerStep];
  CHECK_EQUAL(0U, node->transmit(0, tx, Node::kMaxTxPerStep));
  CHECK_EQUAL(0U, node->transmit(200000, tx, Node::kMaxTxPerStep));
  CHECK_EQUAL(0U, node->statistics().status_frames);
}

// The default N_Cr of the route channel's ISO-TP receiver is 1 s (1000000 us), and a reception is
// abandoned only when MORE than that has passed since its first frame (isotp_rx.hpp: now - last >
// n_cr_us): a poll exactly 1 s after the first frame keeps it, one 1 us later answers it
// TRANSPORT_ERROR (killed mutant route_node.hpp:65 1000000 -> 1000001, which still waits then).
TEST(RouteNodeEdges, ReceptionTimesOutOneMicrosecondAfterTheDefaultNcr) {
  Rig r;
  const std::vector<std::uint8_t> m = encode(make_route(3, kLine), 1);
  isotp::Sender<512> sender;
  start_route_sender(sender, m, r.t);
  can::Frame ff;
  CHECK(sender.next_frame(r.t, ff));
  CHECK(r.node->on_frame(ff, r.t));  // FF at t: a multi-frame reception starts
  r.node->poll(r.t + 1000000);
  CHECK_EQUAL(0U, r.node->statistics().transport_errors);
  CHECK_EQUAL(0U, r.node->isotp_statistics().timeouts);
  r.node->poll(r.t + 1000001);
  CHECK_EQUAL(1U, r.node->statistics().transport_errors);
  CHECK_EQUAL(1U, r.node->isotp_statistics().timeouts);
  can::Frame tx[Node::kMaxTxPerStep];
  CHECK(r.node->transmit(r.t + 1000001, tx, Node::kMaxTxPerStep) >= 1U);
  CHECK_EQUAL(rr(route::RouteResult::TransportError), rr(r.last_answer()));
}

// Progress counts along the route proper, from where it begins after an approach: the 50 m line
// (0, 0, 0) -> (50, 0, 0) received at the pose (-10, 5, 1.0) is driven after an approach leg of
// route_start_s_m = rs >= hypot(10, 5) m, so f = (s - rs) / (length - rs) with length - rs = 50 m.
// At 5 m/s, TRACKING from t0: at t0 + (rs + 25) / 5 s (s = rs + 25) the progress is 0.5 x 200 = 100,
// at t0 + length / 5 s (the end) 200 (killed mutant route_node.hpp:323 `length - rs` -> `+`: it
// divides by 50 + 2 rs > 72 m, 25 / 72 x 200 < 70 and 50 / 72 x 200 < 139).
TEST(RouteNodeEdges, ProgressAfterAnApproachCountsFromTheRouteStart) {
  Rig r;
  r.app.meas = FakeApp::Meas{-10, 5, 1.0};
  r.period();
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK_EQUAL(rr(route::RouteResult::Accepted), rr(r.last_answer()));
  CHECK(r.node->active_plan().approach);
  const double rs = r.node->active_plan().route_start_s_m;
  const double len = r.node->active()->length_m();
  CHECK(rs >= std::hypot(10.0, 5.0));
  DOUBLES_EQUAL(50.0, len - rs, 1e-6);
  r.app.st = ecu::SupervisorState::Tracking;
  r.app.t0 = r.t;
  r.node->end_step(r.app, r.t);
  const std::int64_t at[2] = {r.t + std::llround((rs + 25.0) / 5.0 * 1e6), r.t + std::llround(len / 5.0 * 1e6)};
  const int expected[2] = {100, 200};
  expect_progress_at(r, at, expected, 2);
}

// The answer queue is first in, first out, and each answer's frame carries its own result and
// route id. A route (id 3) is submitted and not planned, so four more messages and a reception
// abandoned by the platform are answered while the job is pending: BUSY 4, BUSY 5,
// TRANSPORT_ERROR 0 (report_transport_error names no route), BUSY 7. One transmit with room for
// all writes them in that order, then the first periodic status (the last answer again, BUSY 7),
// alive counters 0..4. Then three more answers, BUSY 8, BUSY 9, TRANSPORT_ERROR 0, sent one per
// transmit (room for one frame): one each, in order, and nothing more once the queue is empty
// (the periodic status is due 100 ms after the last answer). Killed mutants route_node.hpp:223
// `++i` -> `--i` (only the second entry moves up: 4, 5, 5, 5 and 8, 9, 9) and `i - 1` -> `i - 0`
// (no shift: 4, 4, 4, 4 and 8, 8, 8).
TEST(RouteNodeEdges, AnswersGoOutInTheOrderTheyWereQueued) {
  Rig r;
  r.send(encode(make_route(3, kLine), 1));  // the job: pending until plan_pending()
  CHECK(r.node->work_pending());
  r.send(encode(make_route(4, kLine), 2));
  r.send(encode(make_route(5, kLine), 3));
  r.node->report_transport_error();
  r.send(encode(make_route(7, kLine), 4));
  CHECK_EQUAL(0U, r.node->statistics().answers_dropped);
  using Rs = can::gen::RouteStatus<double>;
  const int busy = rr(route::RouteResult::Busy);
  const int terr = rr(route::RouteResult::TransportError);
  can::Frame tx[Node::kMaxTxPerStep];
  CHECK_EQUAL(5U, r.node->transmit(r.t, tx, Node::kMaxTxPerStep));
  const int results[5] = {busy, busy, terr, busy, busy};
  const int ids[5] = {4, 5, 0, 7, 7};
  for (int i = 0; i < 5; ++i) {
    CHECK_EQUAL(results[i], static_cast<int>(can::decode_raw(Rs::kRouteResult, tx[i].data).value));
    CHECK_EQUAL(ids[i], static_cast<int>(can::decode_raw(Rs::kRouteId, tx[i].data).value));
    CHECK_EQUAL(i, static_cast<int>(can::alive_counter(tx[i])));
  }
  CHECK_EQUAL(4U, r.node->statistics().answers);
  CHECK_EQUAL(5U, r.node->statistics().status_frames);
  CHECK(r.node->work_pending());  // the route itself is still to be planned
  r.send(encode(make_route(8, kLine), 5));
  r.send(encode(make_route(9, kLine), 6));
  r.node->report_transport_error();
  const int results1[3] = {busy, busy, terr};
  const int ids1[3] = {8, 9, 0};
  for (int i = 0; i < 3; ++i) {
    can::Frame one[1];
    CHECK_EQUAL(1U, r.node->transmit(r.t, one, 1));
    CHECK_EQUAL(results1[i], static_cast<int>(can::decode_raw(Rs::kRouteResult, one[0].data).value));
    CHECK_EQUAL(ids1[i], static_cast<int>(can::decode_raw(Rs::kRouteId, one[0].data).value));
    CHECK_EQUAL(results1[i], rr(r.last_answer()));
    CHECK_EQUAL(ids1[i], static_cast<int>(r.node->last_route_id()));
  }
  CHECK_EQUAL(0U, r.node->transmit(r.t, tx, Node::kMaxTxPerStep));
  CHECK_EQUAL(7U, r.node->statistics().answers);
}

// A waypoint's heading is heading_1e4_rad / 10^4 rad: raw 15708 is 1.5708 rad and raw -7854 is
// -0.7854 rad (waypoint_pose, to the last bit: both are the correctly rounded quotients), and a
// route planned from (0, 0, -0.7854) to (30, 30, 1.5708) starts and ends with exactly those
// headings (the CC-Dubins path connects the two poses; 1e-9 rad). Killed mutant route_plan.hpp:74
// 10000 -> 9999 (headings 1.5709571 and -0.7854785 rad, off by 1.6e-4 and 7.9e-5 rad).
TEST(RouteNodeEdges, WaypointHeadingIsTenThousandthsOfARadian) {
  route::WaypointRaw w{};
  w.x_mm = 30000;
  w.y_mm = -1500;
  w.heading_1e4_rad = 15708;
  const Pose2<double> p = ecu::waypoint_pose<double>(w);
  DOUBLES_EQUAL(30.0, p.x_m, 0.0);
  DOUBLES_EQUAL(-1.5, p.y_m, 0.0);
  DOUBLES_EQUAL(1.5708, p.psi_rad, 0.0);
  w.heading_1e4_rad = -7854;
  DOUBLES_EQUAL(-0.7854, ecu::waypoint_pose<double>(w).psi_rad, 0.0);
  auto pl = default_planner();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  const route::RouteRaw r = make_route(1, {{0, 0, -0.7854}, {30, 30, 1.5708}});
  LONGS_EQUAL(-7854, r.waypoints[0].heading_1e4_rad);
  LONGS_EQUAL(15708, r.waypoints[1].heading_1e4_rad);
  CHECK(pl->plan(r, nullptr, *out, info) == route::RouteResult::Accepted);
  CHECK(out->size() > 0U);
  DOUBLES_EQUAL(-0.7854, out->path()[0].start.psi_rad, 1e-9);
  const Pose2<double> end = planner::end_pose(out->path()[out->size() - 1]);
  DOUBLES_EQUAL(30.0, end.x_m, 1e-6);
  DOUBLES_EQUAL(30.0, end.y_m, 1e-6);
  DOUBLES_EQUAL(1.5708, end.psi_rad, 1e-9);
}

// ROUTE_ID of an answer is the message's bytes 2..3 (u16 LE) whenever the message has them, "0 if
// unreadable" (docs/protocol.md): a 4-byte message {1, 0, 0x2A, 0x01} (far below the 50-byte
// minimum) is answered BAD_LENGTH with route id 0x012A = 298, and BUSY 298 while a job is pending;
// a 3-byte one, whose id is cut off, BAD_LENGTH with route id 0 (killed mutant route_node.hpp:164
// `len >= 4` -> `len > 4`, which reads no id from a 4-byte message and answers 0).
TEST(RouteNodeEdges, FourByteMessageIsAnsweredWithItsRouteId) {
  Rig r;
  using Rs = can::gen::RouteStatus<double>;
  const std::vector<std::uint8_t> four = {1, 0, 0x2A, 0x01};
  r.send(four);
  r.period();  // planned (checked) at the end of the period
  r.period();  // answered at the next boundary, sent by this transmit
  CHECK_EQUAL(rr(route::RouteResult::BadLength), rr(r.last_answer()));
  CHECK_EQUAL(298, static_cast<int>(r.node->last_route_id()));
  CHECK(!r.out.empty());
  CHECK_EQUAL(rr(route::RouteResult::BadLength),
              static_cast<int>(can::decode_raw(Rs::kRouteResult, r.out.back().data).value));
  CHECK_EQUAL(298, static_cast<int>(can::decode_raw(Rs::kRouteId, r.out.back().data).value));
  // while a job is pending the same message is answered BUSY, with its id
  r.send(encode(make_route(3, kLine), 1));
  CHECK(r.node->work_pending());
  r.send(four);
  r.period(false);
  CHECK_EQUAL(rr(route::RouteResult::Busy), rr(r.last_answer()));
  CHECK_EQUAL(298, static_cast<int>(r.node->last_route_id()));
  (void)r.node->plan_pending();
  r.period();  // route 3 accepted
  CHECK_EQUAL(rr(route::RouteResult::Accepted), rr(r.last_answer()));
  CHECK_EQUAL(3, static_cast<int>(r.node->last_route_id()));
  // three bytes: the id's high byte is missing, ROUTE_ID 0
  r.send(std::vector<std::uint8_t>{1, 0, 0x2A});
  r.period();
  r.period();
  CHECK_EQUAL(rr(route::RouteResult::BadLength), rr(r.last_answer()));
  CHECK_EQUAL(0, static_cast<int>(r.node->last_route_id()));
  CHECK_EQUAL(0, static_cast<int>(can::decode_raw(Rs::kRouteId, r.out.back().data).value));
}

// "Ahead of the join point" is any positive distance along the join heading, however small: on the
// 50 m line (0, 0, 0) at 5 m/s cut at 1 s, the join is 5 m later at (10, 0, 0). The route
// (10.5, 0, 0), (30, 0, 0), (45, 0, 0) has its first waypoint 0.5 m ahead (dot product 0.5 > 0): it is
// joined there, so the join leg (the approach) is the 0.5 m line to it and the route proper begins
// at 5 + 0.5 = 5.5 m; the new path is 5 + 35 = 40 m, all on the x axis. Killed mutant
// route_plan.hpp:163 `> S(0)` -> `> S(1)` (a threshold of 1 m: the first waypoint is skipped, the
// join leg goes to (30, 0, 0), route_start_s_m = 5 + 20 = 25 m).
TEST(RouteNodeEdges, WaypointHalfAMetreAheadOfTheJoinIsJoined) {
  planner::CcPath<double, 64> p;
  CHECK(p.push(line_segment(Pose2<double>{0, 0, 0}, 50.0)) == Status::Ok);
  auto cur = std::make_unique<Traj>();
  CHECK(cur->build(p, 5.0) == Status::Ok);
  auto pl = default_planner();  // lead max(2 m, 5 m/s x 1 s) = 5 m
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan_join(*cur, 1.0, make_route(2, {{10.5, 0, 0}, {30, 0, 0}, {45, 0, 0}}), *out, info) ==
        route::RouteResult::Accepted);
  check_straight_join(info, *out, 5.0, Pose2<double>{10, 0, 0});
  CHECK(info.approach);
  DOUBLES_EQUAL(5.5, info.route_start_s_m, 1e-9);
  DOUBLES_EQUAL(40.0, out->length_m(), 1e-9);
  const Pose2<double> end = planner::end_pose(out->path()[out->size() - 1]);
  DOUBLES_EQUAL(45.0, end.x_m, 1e-9);
  DOUBLES_EQUAL(0.0, end.y_m, 1e-9);
}

// A planning that is refused leaves no planning facts: plan() and plan_join() reset `info` first,
// so after an accepted route (the 50 m line at 5 m/s: 10 s, duration_us 10^7) a refused one
// (kappa_max 0: INFEASIBLE) reports PlannedRoute's defaults, no duration among them (0, as the
// doc of duration_us has no path time to give); a node that has applied no route reports the same
// defaults in active_plan() (killed mutant route_plan.hpp:68 `duration_us{0}` -> `{1}`).
TEST(RouteNodeEdges, RefusedPlanningReportsNoDuration) {
  const ecu::PlannedRoute<double> none{};
  CHECK_EQUAL(0, none.duration_us);
  auto pl = default_planner();
  auto cur = std::make_unique<Traj>();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan(make_route(1, kLine), nullptr, *cur, info) == route::RouteResult::Accepted);
  CHECK(std::llabs(info.duration_us - 10000000) <= 1);
  route::RouteRaw k0 = make_route(2, {{10, 0, 0}, {80, 0, 0}});
  k0.kappa_max_1e6_per_m = 0;
  CHECK(pl->plan(k0, nullptr, *out, info) == route::RouteResult::Infeasible);
  CHECK_EQUAL(0, info.duration_us);
  CHECK(!info.approach);
  CHECK(!info.joined);
  DOUBLES_EQUAL(0.0, info.route_start_s_m, 0.0);
  CHECK(pl->plan_join(*cur, 1.0, make_route(2, {{10, 0, 0}, {80, 0, 0}}), *out, info) == route::RouteResult::Accepted);
  CHECK(info.duration_us > 0);
  CHECK(pl->plan_join(*cur, 1.0, k0, *out, info) == route::RouteResult::Infeasible);
  CHECK_EQUAL(0, info.duration_us);
  CHECK(!info.joined);
  DOUBLES_EQUAL(0.0, info.join_s_m, 0.0);
  Rig r;
  CHECK_EQUAL(0, r.node->active_plan().duration_us);
  CHECK(!r.node->active_plan().approach);
  CHECK(!r.node->active_plan().joined);
}

// "Ahead of the join point" is a strictly positive distance along the join heading: on the 50 m
// line (0, 0, 0) at 5 m/s cut at 1 s, the join is 5 m later at exactly (10, 0, 0) heading 0
// (s = 5 x 1.0 and 5 + 5 are exact), so the first waypoint (10, 3, 0), abeam, has a dot product of
// exactly (10 - 10) x 1 + (3 - 0) x 0 = 0: not ahead, it is skipped and the join leg is the 30 m
// line to (40, 0, 0): route_start_s_m = 5 + 30 = 35 m, the path 5 + 30 + 10 = 45 m on the x axis
// (killed mutant route_plan.hpp:163 `> S(0)` -> `>= S(0)`, which joins the abeam waypoint: a
// CC-Dubins detour 3 m to the side, route_start_s_m and the length metres longer).
TEST(RouteNodeEdges, WaypointAbeamOfTheJoinIsSkipped) {
  planner::CcPath<double, 64> p;
  CHECK(p.push(line_segment(Pose2<double>{0, 0, 0}, 50.0)) == Status::Ok);
  auto cur = std::make_unique<Traj>();
  CHECK(cur->build(p, 5.0) == Status::Ok);
  auto pl = default_planner();  // lead max(2 m, 5 m/s x 1 s) = 5 m
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  const route::RouteRaw r = make_route(2, {{10, 3, 0}, {40, 0, 0}, {50, 0, 0}});
  const Pose2<double> w0 = ecu::waypoint_pose<double>(r.waypoints[0]);
  DOUBLES_EQUAL(10.0, w0.x_m, 0.0);
  DOUBLES_EQUAL(3.0, w0.y_m, 0.0);
  CHECK(pl->plan_join(*cur, 1.0, r, *out, info) == route::RouteResult::Accepted);
  DOUBLES_EQUAL(10.0, info.join_pose.x_m, 0.0);  // exactly: the dot product is exactly 0
  DOUBLES_EQUAL(0.0, info.join_pose.y_m, 0.0);
  DOUBLES_EQUAL(0.0, info.join_pose.psi_rad, 0.0);
  check_straight_join(info, *out, 5.0, Pose2<double>{10, 0, 0});
  DOUBLES_EQUAL(35.0, info.route_start_s_m, 1e-9);
  DOUBLES_EQUAL(45.0, out->length_m(), 1e-9);
  for (std::size_t i = 0; i < out->size(); ++i) DOUBLES_EQUAL(0.0, out->path()[i].start.y_m, 1e-9);
  const Pose2<double> end = planner::end_pose(out->path()[out->size() - 1]);
  DOUBLES_EQUAL(50.0, end.x_m, 1e-9);
  DOUBLES_EQUAL(0.0, end.y_m, 1e-9);
}

// The swap deadline of a join is the time the vehicle reaches the join point, t_cut + join_s / v,
// and a swap at that very microsecond is too late. The 50 m line (route 3) is loaded, TRACKING
// from t0; a route submitted at t0 + 1 s is cut at s = 5 x 1.0 = 5 m and joined at 5 + 5 = 10 m:
// join_s = 5 m exactly (checked on a planner of its own), 5 / 5 m/s = 1 s, deadline t_cut + 10^6 us.
// Planned at once but swapped only at t_cut + 10^6 us (a planning context slower than the
// travel to the join): BUSY, nothing joined. The next route, cut at t0 + 2 s (join_s 15 - 10 = 5 m
// again), swapped 1 us before its deadline: ACCEPTED and joined (killed mutants route_node.hpp:349
// `now < t_join` -> `<=`, which joins at the deadline, and 348 `join_s / v` -> `*`, deadline 25 s
// after the cut).
TEST(RouteNodeEdges, JoinSwappedAtItsDeadlineIsTooLate) {
  {
    auto pl = default_planner();
    auto line = std::make_unique<Traj>();
    auto out = std::make_unique<Traj>();
    ecu::PlannedRoute<double> info;
    CHECK(pl->plan(make_route(3, kLine), nullptr, *line, info) == route::RouteResult::Accepted);
    CHECK(pl->plan_join(*line, 1.0, make_route(5, {{20, 0, 0}, {80, 0, 0}}), *out, info) ==
          route::RouteResult::Accepted);
    DOUBLES_EQUAL(5.0, info.join_s_m, 0.0);
    DOUBLES_EQUAL(5.0, out->speed_m_s(), 0.0);
    CHECK(pl->plan_join(*line, 2.0, make_route(6, {{20, 0, 0}, {80, 0, 0}}), *out, info) ==
          route::RouteResult::Accepted);
    DOUBLES_EQUAL(5.0, info.join_s_m, 0.0);
  }
  Rig r;
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK_EQUAL(rr(route::RouteResult::Accepted), rr(r.last_answer()));
  r.app.st = ecu::SupervisorState::Tracking;
  const std::int64_t t0 = r.t;
  r.app.t0 = t0;
  r.node->end_step(r.app, t0);
  can::Frame tx[Node::kMaxTxPerStep];
  const std::vector<std::uint8_t> m5 = encode(make_route(5, {{20, 0, 0}, {80, 0, 0}}), 2);
  const std::int64_t cut5 = t0 + 1000000;
  r.node->submit(m5.data(), m5.size(), cut5);
  CHECK(r.node->plan_pending());
  r.node->begin_step(r.app, cut5 + 1000000);  // at the deadline
  (void)r.node->transmit(cut5 + 1000000, tx, Node::kMaxTxPerStep);
  CHECK_EQUAL(rr(route::RouteResult::Busy), rr(r.last_answer()));
  CHECK_EQUAL(5, static_cast<int>(r.node->last_route_id()));
  CHECK_EQUAL(0, r.app.joins);
  CHECK_EQUAL(3, static_cast<int>(r.node->active_route_id()));
  r.node->end_step(r.app, cut5 + 1000000);
  const std::vector<std::uint8_t> m6 = encode(make_route(6, {{20, 0, 0}, {80, 0, 0}}), 3);
  const std::int64_t cut6 = t0 + 2000000;
  r.node->submit(m6.data(), m6.size(), cut6);
  CHECK(r.node->plan_pending());
  r.node->begin_step(r.app, cut6 + 999999);  // 1 us before the deadline
  (void)r.node->transmit(cut6 + 999999, tx, Node::kMaxTxPerStep);
  CHECK_EQUAL(rr(route::RouteResult::Accepted), rr(r.last_answer()));
  CHECK_EQUAL(6, static_cast<int>(r.node->last_route_id()));
  CHECK_EQUAL(1, r.app.joins);
  CHECK_EQUAL(6, static_cast<int>(r.node->active_route_id()));
  CHECK(r.node->active_plan().joined);
  DOUBLES_EQUAL(5.0, r.node->active_plan().join_s_m, 0.0);
}

// The progress is sampled only for a step that sends a ROUTE_STATUS (progress_raw(): "last
// reported"): 50 m line adopted at 5 m/s, TRACKING from 1 s, so the progress is 20 (t - 1 s)
// counts. An answer at 6 s with room for one frame goes out with 100 (its periodic status is due
// 100 ms later); at 6.05 s the first periodic status goes out (none was sent yet), sampled then:
// 101; at 6.1 s nothing is due (no frame) and progress_raw() stays 101; at 6.15 s the next periodic
// status: 103 (killed mutant route_node.hpp:212 `!have_periodic_` -> `have_periodic_`, which sends
// the first periodic status with the stale 100 and samples 102 at 6.1 s without sending it).
TEST(RouteNodeEdges, ProgressIsSampledOnlyWhenAStatusGoesOut) {
  Rig r;
  auto line = std::make_unique<Traj>();
  auto pl = default_planner();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan(make_route(1, kLine), nullptr, *line, info) == route::RouteResult::Accepted);
  r.node->adopt(line.get());
  r.app.st = ecu::SupervisorState::Tracking;
  r.app.t0 = 1000000;
  r.node->end_step(r.app, 1000000);
  using Rs = can::gen::RouteStatus<double>;
  can::Frame tx[Node::kMaxTxPerStep];
  r.node->report_transport_error();
  CHECK_EQUAL(1U, r.node->transmit(6000000, tx, 1));  // the answer only
  CHECK_EQUAL(100, static_cast<int>(can::decode_raw(Rs::kRouteProgress, tx[0].data).value));
  CHECK_EQUAL(1U, r.node->transmit(6050000, tx, Node::kMaxTxPerStep));  // the first periodic
  CHECK_EQUAL(101, r.node->progress_raw());
  CHECK_EQUAL(101, static_cast<int>(can::decode_raw(Rs::kRouteProgress, tx[0].data).value));
  CHECK_EQUAL(0U, r.node->transmit(6100000, tx, Node::kMaxTxPerStep));  // next periodic at 6.15 s
  CHECK_EQUAL(101, r.node->progress_raw());
  CHECK_EQUAL(1U, r.node->transmit(6150000, tx, Node::kMaxTxPerStep));
  CHECK_EQUAL(103, r.node->progress_raw());
  CHECK_EQUAL(103, static_cast<int>(can::decode_raw(Rs::kRouteProgress, tx[0].data).value));
}

// The route channel's flow control is padded (RouteNodeConfig's RxConfig: pad_flow_control true,
// padding 0xCC): the FC.CTS answering a first frame has DLC 8, BS 0 and STmin 0 (the defaults
// asked of the sender) and 0xCC in bytes 3..7, on the 11-bit id 0x6A8 (killed mutant
// route_node.hpp:65 `true` -> `false`: DLC 3 and zeros in bytes 3..7, isotp_rx.hpp emit_fc).
TEST(RouteNodeEdges, FlowControlIsPaddedToEightBytesWith0xCC) {
  Rig r;  // configured with the default RouteNodeConfig
  const std::vector<std::uint8_t> m = encode(make_route(3, kLine), 1);
  isotp::Sender<512> sender;
  start_route_sender(sender, m, r.t);
  can::Frame ff;
  CHECK(sender.next_frame(r.t, ff));
  CHECK(r.node->on_frame(ff, r.t));  // FF: a flow control is due
  can::Frame tx[Node::kMaxTxPerStep];
  CHECK(r.node->transmit(r.t, tx, Node::kMaxTxPerStep) >= 1U);
  CHECK_EQUAL(ecu::kRouteFlowControlId, tx[0].id);
  CHECK(!tx[0].extended);
  CHECK_EQUAL(8U, static_cast<unsigned>(tx[0].len));
  CHECK_EQUAL(0x30, tx[0].data[0]);  // FC.CTS
  CHECK_EQUAL(0, tx[0].data[1]);     // BS 0: one flow control for the whole message
  CHECK_EQUAL(0, tx[0].data[2]);     // STmin 0
  for (std::size_t i = 3; i < 8; ++i) CHECK_EQUAL(0xCC, tx[0].data[i]);
  CHECK(sender.on_frame(tx[0], r.t));
}

// The approach length of an engage-from-anywhere plan sums the approach leg's segments only, also
// when the planner has planned before: a U-turn route (0, 0, 0) -> (0, 20, pi) -> (0, 40, 0)
// planned first leaves its legs (clothoids and arcs of non-zero length) in the planner's leg
// buffer; then the 50 m line (0, 0, 0) -> (50, 0, 0) from the pose (-10, 5, 1.0): the route
// proper is that one 50 m line, so route_start_s_m = length - 50 m, the same as from a fresh
// planner (killed mutant route_plan.hpp:212 `j < o.size()` -> `<=`, which also adds the stale
// segment just past the approach leg and starts the route later).
TEST(RouteNodeEdges, ApproachLengthIgnoresAnEarlierPlanningsSegments) {
  auto fresh = default_planner();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  const Pose2<double> pose{-10, 5, 1.0};
  CHECK(fresh->plan(make_route(1, kLine), &pose, *out, info) == route::RouteResult::Accepted);
  CHECK(info.approach);
  const double rs = info.route_start_s_m;
  DOUBLES_EQUAL(out->length_m() - 50.0, rs, 1e-9);
  CHECK(rs >= std::hypot(10.0, 5.0));
  auto pl = default_planner();
  CHECK(pl->plan(make_route(2, {{0, 0, 0}, {0, 20, 3.1416}, {0, 40, 0}}), nullptr, *out, info) ==
        route::RouteResult::Accepted);
  CHECK(out->size() > 10U);  // more segments than the approach leg below has
  CHECK(pl->plan(make_route(1, kLine), &pose, *out, info) == route::RouteResult::Accepted);
  CHECK(info.approach);
  DOUBLES_EQUAL(out->length_m() - 50.0, info.route_start_s_m, 1e-9);
  DOUBLES_EQUAL(rs, info.route_start_s_m, 1e-12);
}

// A join less than 1 m into the path, on a line that a turn follows: the 10 m line then two left
// arcs (kappa 0.1, 5 m each) at 1 m/s, default lead max(2 m, 1 m/s x 1 s) = 2 m. Cut at -1.5 s
// (s = -1.5 m, on the lead-in line): s_min = 0.5 m lies on the first line, so the join is there,
// 2 m after the cut at (0.5, 0, 0), the kept part the 1.5 m lead-in and 0.5 m of the line. With a
// lead of 0.25 m (join_lead_min_m 0.25, join_lead_s 0) and a cut at 0.5 s (s = 0.5 m on the line),
// s_min = 0.75 m: joined 0.25 m after the cut at (0.75, 0, 0), one 0.25 m piece of the line
// (killed mutant route_plan.hpp:260 `join >= 0` -> `>= 1`, which takes a join below 1 m for none
// and goes on past it: the kept part gets the arcs too, after a gap from the piece's end to the
// line's end at (10, 0, 0), which the trajectory build refuses: INFEASIBLE).
TEST(RouteNodeEdges, JoinLessThanOneMetreIntoThePath) {
  planner::CcPath<double, 64> p;
  CHECK(p.push(line_segment(Pose2<double>{0, 0, 0}, 10.0)) == Status::Ok);
  const planner::CcPath<double, 64> bend = arcs<64>(0.1, {5.0, 5.0});
  for (std::size_t i = 0; i < bend.size(); ++i) {
    planner::Segment<double> a = bend[i];
    a.start.x_m += 10.0;  // the arcs start at the line's end (10, 0, 0)
    CHECK(p.push(a) == Status::Ok);
  }
  auto cur = std::make_unique<Traj>();
  CHECK(cur->build(p, 1.0) == Status::Ok);
  const route::RouteRaw r = make_route(2, {{30, 0, 0}, {60, 0, 0}}, 1.0);
  auto pl = default_planner();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan_join(*cur, -1.5, r, *out, info) == route::RouteResult::Accepted);
  CHECK(info.joined);
  DOUBLES_EQUAL(2.0, info.join_s_m, 1e-12);
  DOUBLES_EQUAL(0.5, info.join_pose.x_m, 1e-12);
  DOUBLES_EQUAL(0.0, info.join_pose.y_m, 1e-12);
  DOUBLES_EQUAL(0.0, info.join_pose.psi_rad, 1e-12);
  CHECK(out->path()[0].type == planner::SegmentType::Line);
  DOUBLES_EQUAL(-1.5, out->path()[0].start.x_m, 1e-12);
  DOUBLES_EQUAL(1.5, out->path()[0].length_m, 1e-12);
  CHECK(out->path()[1].type == planner::SegmentType::Line);
  DOUBLES_EQUAL(0.0, out->path()[1].start.x_m, 1e-12);
  DOUBLES_EQUAL(0.5, out->path()[1].length_m, 1e-12);
  DOUBLES_EQUAL(61.5, out->length_m(), 1e-9);  // 2 m kept + the 29.5 m join leg + the route's 30 m
  ecu::RoutePlanConfig<double> shortlead;
  shortlead.join_lead_min_m = 0.25;
  shortlead.join_lead_s = 0.0;
  CHECK(pl->configure(shortlead) == Status::Ok);
  CHECK(pl->plan_join(*cur, 0.5, r, *out, info) == route::RouteResult::Accepted);
  check_straight_join(info, *out, 0.25, Pose2<double>{0.75, 0, 0});
  DOUBLES_EQUAL(59.5, out->length_m(), 1e-9);  // 0.25 m kept + the 29.25 m join leg + 30 m
}

// The two trajectory buffers alternate: each accepted route is planned into the buffer that is
// not driven and swapped in, so three routes loaded in READY (the 50 m line id 3, then the 60 m
// and 70 m lines ids 4 and 5 from the same start (0, 0, 0), the pose on it: no approach) are
// driven from buffer A, B, then A again, and the third planning leaves B (route 4's 60 m line,
// driven until the swap) as it was (killed mutant route_node.hpp:357 `1 - spare_` -> `1 + spare_`:
// after the second swap the spare index is 2, past the two buffers).
TEST(RouteNodeEdges, ThreeSuccessiveRoutesAlternateTheTwoBuffers) {
  Rig r;
  const std::uint16_t ids[3] = {3, 4, 5};
  const double lengths[3] = {50.0, 60.0, 70.0};
  const Traj* driven[3] = {nullptr, nullptr, nullptr};
  for (int i = 0; i < 3; ++i) {
    r.send(encode(make_route(ids[i], {{0, 0, 0}, {lengths[i], 0, 0}}), static_cast<std::uint32_t>(i + 1)));
    r.period();  // planned
    r.period();  // swapped at the boundary, answered
    CHECK_EQUAL(rr(route::RouteResult::Accepted), rr(r.last_answer()));
    CHECK_EQUAL(static_cast<int>(ids[i]), static_cast<int>(r.node->active_route_id()));
    CHECK_EQUAL(i + 1, r.app.loads);
    driven[i] = r.node->active();
    CHECK(driven[i] != nullptr);
    CHECK(r.app.loaded == driven[i]);
    CHECK(!r.node->active_plan().approach);
    DOUBLES_EQUAL(lengths[i], driven[i]->length_m(), 1e-9);
  }
  CHECK(driven[1] != driven[0]);
  CHECK(driven[2] == driven[0]);
  DOUBLES_EQUAL(60.0, driven[1]->length_m(), 1e-9);  // route 4's buffer untouched by route 5's planning
  CHECK_EQUAL(3U, r.node->statistics().accepted);
}

// "On the route's start" includes a heading difference equal to on_start_max_rad. With the
// tolerance 0.5 rad (exact in binary) and the first waypoint (0, 0, 0.25) (raw 2500 / 10^4 =
// 0.25, exact), the poses (0, 0, 0.75) and (0, 0, -0.25) differ from it by exactly +-0.5 (exact
// differences; wrap_pi adds and removes the double pi, and 0.5 + pi is exact, as pi and 0.5 are
// both multiples of 2^-51 below 4): on the start; the pose (0, 0, 0.7501) (0.5001 off, the next
// heading of the wire grid) is not. So plan() from (0, 0, 0.75) plans the route as received (no
// approach, the path starts on the waypoint) and from (0, 0, 0.7501) an approach (killed mutant
// route_plan.hpp:179 `<= on_start_max_rad` -> `<`, for which the tie is off the start).
TEST(RouteNodeEdges, HeadingExactlyAtTheOnStartToleranceIsOnTheStart) {
  ecu::RoutePlanConfig<double> c;
  c.on_start_max_rad = 0.5;
  auto pl = std::make_unique<ecu::RoutePlanner<double, Traj>>();
  CHECK(pl->configure(c) == Status::Ok);
  const route::RouteRaw route = make_route(2, {{0, 0, 0.25}, {50, 0, 0.25}});
  const Pose2<double> w = ecu::waypoint_pose<double>(route.waypoints[0]);
  DOUBLES_EQUAL(0.25, w.psi_rad, 0.0);
  CHECK(pl->on_pose(Pose2<double>{0, 0, 0.75}, w));
  CHECK(pl->on_pose(Pose2<double>{0, 0, -0.25}, w));
  CHECK(!pl->on_pose(Pose2<double>{0, 0, 0.7501}, w));
  CHECK(!pl->on_pose(Pose2<double>{0, 0, -0.2501}, w));
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  const Pose2<double> at_tie{0, 0, 0.75};
  CHECK(pl->plan(route, &at_tie, *out, info) == route::RouteResult::Accepted);
  CHECK(!info.approach);
  DOUBLES_EQUAL(0.0, info.route_start_s_m, 0.0);
  DOUBLES_EQUAL(0.0, out->path()[0].start.x_m, 0.0);
  DOUBLES_EQUAL(0.25, out->path()[0].start.psi_rad, 0.0);
  const Pose2<double> past{0, 0, 0.7501};
  CHECK(pl->plan(route, &past, *out, info) == route::RouteResult::Accepted);
  CHECK(info.approach);
  DOUBLES_EQUAL(0.7501, out->path()[0].start.psi_rad, 0.0);
}

// The route channel's default receive buffer (kRouteRxCapacity, RouteNode's default RxCapacity)
// is 512 bytes. The largest route (16 waypoints) is 258 bytes and 512 is no route size (50 + 13 n),
// so the bound shows only with messages longer than any route: a 512-byte message (version 1,
// route id 0x1234) over ISO-TP (first frame length 0x200, FC.CTS, then 73 CFs: 6 + 72 x 7 + 2
// bytes) arrives whole and is checked (BAD_LENGTH 0x1234), a first frame announcing 513 bytes is
// refused (FC.OVFLW 0x32, an ISO-TP overflow answered TRANSPORT_ERROR 0); a whole message from
// the platform's stack (submit): 512 bytes become a job (BAD_LENGTH 0x1234), 513 bytes are
// TRANSPORT_ERROR 0x1234 at once, no job. Killed mutants route_node.hpp:59 512 -> 511 (the
// 512-byte first frame gets FC.OVFLW) and 512 -> 513 (the 513-byte first frame gets FC.CTS).
TEST(RouteNodeEdges, DefaultReceiveBufferTakesExactly512Bytes) {
  using BigNode = ecu::RouteNode<double, Traj, FakeAuth, MemStore>;
  using Rs = can::gen::RouteStatus<double>;
  const int bad_length = rr(route::RouteResult::BadLength);
  const int terr = rr(route::RouteResult::TransportError);
  FakeAuth auth;
  MemStore store;
  FakeApp app;  // READY
  auto node = std::make_unique<BigNode>();
  CHECK(node->configure(ecu::RouteNodeConfig<double>{}, auth, store) == Status::Ok);
  node->adopt(nullptr);
  std::int64_t t = 10000;
  node->end_step(app, t);
  std::vector<std::uint8_t> m(513, 0);
  m[route::offset::kVersion] = 1;
  m[route::offset::kRouteId] = 0x34;
  m[route::offset::kRouteId + 1] = 0x12;
  const std::vector<std::uint8_t> m512(m.begin(), m.begin() + 512);
  can::Frame tx[BigNode::kMaxTxPerStep];
  // 512 bytes over ISO-TP: accepted and delivered whole
  isotp::Sender<512> sender;
  start_route_sender(sender, m512, t);
  can::Frame f;
  CHECK(sender.next_frame(t, f));
  CHECK_EQUAL(0x12, f.data[0]);  // FF, length 0x200 = 512
  CHECK_EQUAL(0x00, f.data[1]);
  CHECK(node->on_frame(f, t));
  CHECK(node->transmit(t, tx, BigNode::kMaxTxPerStep) >= 1U);
  CHECK_EQUAL(ecu::kRouteFlowControlId, tx[0].id);
  CHECK_EQUAL(0x30, tx[0].data[0]);  // FC.CTS
  CHECK(sender.on_frame(tx[0], t));
  int cfs = 0;
  while (sender.next_frame(t, f)) {
    CHECK(node->on_frame(f, t));
    ++cfs;
  }
  CHECK_EQUAL(73, cfs);
  CHECK_EQUAL(1U, node->isotp_statistics().messages);
  CHECK_EQUAL(0U, node->isotp_statistics().overflows);
  CHECK_EQUAL(0U, node->statistics().transport_errors);
  CHECK(node->work_pending());
  CHECK(node->plan_pending());
  t += 10000;
  node->begin_step(app, t);
  node->end_step(app, t);
  CHECK(node->transmit(t, tx, BigNode::kMaxTxPerStep) >= 1U);
  CHECK_EQUAL(bad_length, static_cast<int>(can::decode_raw(Rs::kRouteResult, tx[0].data).value));
  CHECK_EQUAL(0x1234, static_cast<int>(can::decode_raw(Rs::kRouteId, tx[0].data).value));
  // a first frame announcing 513 bytes: overflow
  can::Frame ff{};
  ff.id = ecu::kRouteRequestId;
  ff.len = 8;
  ff.data[0] = 0x12;  // FF, length 0x201 = 513
  ff.data[1] = 0x01;
  for (std::size_t i = 2; i < 8; ++i) ff.data[i] = m[i - 2];
  t += 10000;
  CHECK(node->on_frame(ff, t));
  CHECK_EQUAL(1U, node->isotp_statistics().overflows);
  CHECK_EQUAL(1U, node->statistics().transport_errors);
  CHECK(!node->work_pending());
  CHECK(node->transmit(t, tx, BigNode::kMaxTxPerStep) >= 2U);
  CHECK_EQUAL(ecu::kRouteFlowControlId, tx[0].id);
  CHECK_EQUAL(0x32, tx[0].data[0]);  // FC.OVFLW
  CHECK_EQUAL(terr, static_cast<int>(can::decode_raw(Rs::kRouteResult, tx[1].data).value));
  CHECK_EQUAL(0, static_cast<int>(can::decode_raw(Rs::kRouteId, tx[1].data).value));
  // whole messages from the platform's stack: 512 bytes are checked, 513 refused at once
  t += 10000;
  node->submit(m512.data(), m512.size(), t);
  CHECK(node->work_pending());
  CHECK(node->plan_pending());
  t += 10000;
  node->begin_step(app, t);
  node->end_step(app, t);
  CHECK(node->transmit(t, tx, BigNode::kMaxTxPerStep) >= 1U);
  CHECK_EQUAL(bad_length, static_cast<int>(can::decode_raw(Rs::kRouteResult, tx[0].data).value));
  CHECK_EQUAL(0x1234, static_cast<int>(can::decode_raw(Rs::kRouteId, tx[0].data).value));
  t += 10000;
  node->submit(m.data(), m.size(), t);
  CHECK(!node->work_pending());
  CHECK(node->transmit(t, tx, BigNode::kMaxTxPerStep) >= 1U);
  CHECK_EQUAL(terr, static_cast<int>(can::decode_raw(Rs::kRouteResult, tx[0].data).value));
  CHECK_EQUAL(0x1234, static_cast<int>(can::decode_raw(Rs::kRouteId, tx[0].data).value));
  CHECK_EQUAL(3U, node->statistics().messages);
  CHECK_EQUAL(4U, node->statistics().rejected);
  CHECK_EQUAL(0U, node->statistics().accepted);
}

// has_reverse scans from waypoint 0: a route whose only REVERSE flag is on its first waypoint is
// a reversing route, and plan_join refuses it (a join is forward only: INFEASIBLE, not joined),
// while the same route without the flag joins the 50 m line cut at 1 s (join at 10 m, the first
// waypoint (20, 0, 0) ahead of it). Pins route_plan.hpp:91 (docs/mutation-survivors.txt): a scan
// from waypoint 1 misses the flag and joins.
TEST(RouteNodeEdges, ReverseFlagOnTheFirstWaypointMakesAReversingRoute) {
  route::RouteRaw rv = make_route(5, {{20, 0, 0}, {80, 0, 0}});
  CHECK(!ecu::has_reverse(rv));
  rv.waypoints[0].flags = route::kWaypointReverse;
  CHECK(ecu::has_reverse(rv));
  auto pl = default_planner();
  auto cur = std::make_unique<Traj>();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  CHECK(pl->plan(make_route(3, kLine), nullptr, *cur, info) == route::RouteResult::Accepted);
  CHECK(pl->plan_join(*cur, 1.0, make_route(5, {{20, 0, 0}, {80, 0, 0}}), *out, info) == route::RouteResult::Accepted);
  CHECK(info.joined);
  CHECK(pl->plan_join(*cur, 1.0, rv, *out, info) == route::RouteResult::Infeasible);
  CHECK(!info.joined);
  CHECK(!out->ready());
}

// A node configured but never given a start-up route (adopt() not called) has no active route,
// as after adopt(nullptr): active_route_id() 0, no trajectory, the periodic ROUTE_STATUS sends
// ACTIVE_ROUTE_ID 0, and in READY with a fresh pose (5, 5, 1) off the origin end_step posts no
// engage-from-anywhere re-plan (it needs a route from the bus: active id != 0). Pins
// route_node.hpp:415 (docs/mutation-survivors.txt): active_id_ starting at 1 reports route 1 and
// posts an approach for the empty route.
TEST(RouteNodeEdges, NeverAdoptedNodeHasNoActiveRoute) {
  using Rs = can::gen::RouteStatus<double>;
  FakeAuth auth;
  MemStore store;
  FakeApp app;
  app.meas.x_m = 5.0;
  app.meas.y_m = 5.0;
  app.meas.psi_rad = 1.0;
  auto node = std::make_unique<Node>();
  CHECK(node->configure(ecu::RouteNodeConfig<double>{}, auth, store) == Status::Ok);
  CHECK_EQUAL(0, static_cast<int>(node->active_route_id()));
  CHECK(node->active() == nullptr);
  node->begin_step(app, 10000);
  node->end_step(app, 10000);
  CHECK(!node->work_pending());
  CHECK(!node->plan_pending());
  can::Frame tx[Node::kMaxTxPerStep];
  CHECK_EQUAL(1U, node->transmit(10000, tx, Node::kMaxTxPerStep));  // the first periodic status
  CHECK_EQUAL(0, static_cast<int>(can::decode_raw(Rs::kActiveRouteId, tx[0].data).value));
  CHECK_EQUAL(0, static_cast<int>(node->active_route_id()));
}

// plan() holds the approach start and all 16 waypoints (17 poses): from the pose (-10, 5, 1) off
// the first waypoint, the 16 waypoints (0, 0, 0) .. (150, 0, 0) on the x axis are planned with an
// approach; the route proper is the 150 m of lines after it (length - route_start_s_m = 150 m),
// ending at (150, 0, 0). Pins the bound of route_plan.hpp:121 in the host-asan build (a smaller
// array is a stack overflow there; see docs/mutation-survivors.txt).
TEST(RouteNodeEdges, PlanHoldsAnApproachAndSixteenWaypoints) {
  auto pl = default_planner();
  auto out = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  std::vector<Pose2<double>> wps;
  for (int i = 0; i < 16; ++i) wps.push_back(Pose2<double>{10.0 * i, 0, 0});
  const route::RouteRaw r = make_route(4, wps);
  LONGS_EQUAL(16, r.n_waypoints);
  const Pose2<double> pose{-10, 5, 1.0};
  CHECK(pl->plan(r, &pose, *out, info) == route::RouteResult::Accepted);
  CHECK(info.approach);
  DOUBLES_EQUAL(-10.0, out->path()[0].start.x_m, 1e-12);
  DOUBLES_EQUAL(5.0, out->path()[0].start.y_m, 1e-12);
  DOUBLES_EQUAL(150.0, out->length_m() - info.route_start_s_m, 1e-6);
  const Pose2<double> end = planner::end_pose(out->path()[out->size() - 1]);
  DOUBLES_EQUAL(150.0, end.x_m, 1e-6);
  DOUBLES_EQUAL(0.0, end.y_m, 1e-6);
}

// The zero-curvature threshold of a join point is |kappa| <= 1e-9 1/m (route_plan.hpp:238, 247),
// boundary included. Two nearly straight paths of two left arcs, 10 m each, at 5 m/s, cut at
// 0.2 s (s = 1 m) with the default lead max(2 m, 5 m/s x 1 s) = 5 m: s_min = 6 m. With arcs of
// exactly 1e-9 1/m the first arc's end (s = 10 m >= 6 m) counts as zero curvature: joined there,
// 9 m after the cut, one kept piece of 9 m. With 2e-9 1/m no arc end is below the threshold:
// joined at the path's end (s = 20 m, the run-out), 19 m after the cut, kept pieces 9 and 10 m.
// The join poses lie on the circle. The route (30, 0, 0) -> (60, 0, 0) lies ahead of both.
// (Killed mutant route_plan.hpp:238 `1e-9` -> `1e-8`, which joins the 2e-9 path at 10 m too;
// also `1e-10` and 247 `<=` -> `<`, which do not join the 1e-9 path at 10 m.)
TEST(RouteNodeEdges, ZeroCurvatureThresholdOfAJoinPointIsOneNanoPerMetre) {
  auto pl = default_planner();
  const route::RouteRaw r = make_route(2, {{30, 0, 0}, {60, 0, 0}});
  const double kappas[2] = {1e-9, 2e-9};
  const double join_s[2] = {9.0, 19.0};
  const double join_at[2] = {10.0, 20.0};
  const std::size_t pieces[2] = {1, 2};
  for (int i = 0; i < 2; ++i) {
    auto cur = std::make_unique<Traj>();
    CHECK(cur->build(arcs<64>(kappas[i], {10.0, 10.0}), 5.0) == Status::Ok);
    auto out = std::make_unique<Traj>();
    ecu::PlannedRoute<double> info;
    CHECK(pl->plan_join(*cur, 0.2, r, *out, info) == route::RouteResult::Accepted);
    CHECK(info.joined);
    DOUBLES_EQUAL(join_s[i], info.join_s_m, 1e-9);
    // on the circle at s: x = sin(k s) / k = s, y = k s^2 / 2 and psi = k s up to O(k^2 s^3) (< 1e-15)
    const double s = join_at[i];
    DOUBLES_EQUAL(s, info.join_pose.x_m, 1e-9);
    DOUBLES_EQUAL(kappas[i] * s * s / 2.0, info.join_pose.y_m, 1e-13);
    DOUBLES_EQUAL(kappas[i] * s, info.join_pose.psi_rad, 1e-15);
    CHECK(out->path()[0].type == planner::SegmentType::Arc);
    DOUBLES_EQUAL(9.0, out->path()[0].length_m, 1e-9);
    if (pieces[i] == 2) DOUBLES_EQUAL(10.0, out->path()[1].length_m, 1e-9);
    CHECK(info.route_start_s_m > info.join_s_m);
  }
}

// ---------------------------------------------------------------- mutation survivors (docs/mutation-survivors.txt)

// The status period must be positive, and 1 us is: configure() takes status_period_us = 1 (0 is
// refused: UnconfiguredNodeHasAcceptedNoFreshness), and the periodic ROUTE_STATUS then goes out
// at every transmit at least 1 us after the previous one: at t, t + 1 and t + 2 us, one frame each
// (no answer is queued) and none at a second transmit at the same time, 3 status frames (mutant route_node.hpp:97 `status_period_us <= 0` ->
// `<= 1`: InvalidArgument, an inert node that sends nothing).
TEST(RouteNodeEdges, StatusPeriodOfOneMicrosecondIsAccepted) {
  FakeAuth auth;
  MemStore store;
  auto node = std::make_unique<Node>();
  ecu::RouteNodeConfig<double> c;
  c.status_period_us = 1;
  CHECK(node->configure(c, auth, store) == Status::Ok);
  can::Frame tx[Node::kMaxTxPerStep];
  const std::int64_t t = 5000000;
  for (std::int64_t k = 0; k < 3; ++k) {
    CHECK_EQUAL(1U, node->transmit(t + k, tx, Node::kMaxTxPerStep));
    CHECK_EQUAL(can::gen::RouteStatus<double>::kMsg.id, tx[0].id);
    CHECK_EQUAL(0U, node->transmit(t + k, tx, Node::kMaxTxPerStep));  // next one due 1 us later
  }
  CHECK_EQUAL(3U, node->statistics().status_frames);
}

// The first planning after adopt() goes into the first of the two trajectory buffers, the second
// into the other one: loading routes 3 (50 m line) and 4 (60 m line) in READY from the start
// (0, 0, 0) drives &bufs_[0] and then &bufs_[1], so the first driven trajectory lies before the
// second in the node's buffer array (pointer order within one array). (Mutant route_node.hpp:118
// adopt()'s `spare_ = 0` -> `1`: route 3 is planned into bufs_[1], route 4 into bufs_[0]: the
// order is reversed; the trajectories themselves are the same.)
TEST(RouteNodeEdges, FirstRouteAfterAdoptionUsesTheFirstBuffer) {
  Rig r;
  const std::uint16_t ids[2] = {3, 4};
  const double lengths[2] = {50.0, 60.0};
  const Traj* driven[2] = {nullptr, nullptr};
  for (int i = 0; i < 2; ++i) {
    r.send(encode(make_route(ids[i], {{0, 0, 0}, {lengths[i], 0, 0}}), static_cast<std::uint32_t>(i + 1)));
    r.period();  // planned
    r.period();  // swapped at the boundary, answered
    CHECK_EQUAL(rr(route::RouteResult::Accepted), rr(r.last_answer()));
    driven[i] = r.node->active();
    CHECK(driven[i] != nullptr);
    DOUBLES_EQUAL(lengths[i], driven[i]->length_m(), 1e-9);
  }
  CHECK(driven[1] - driven[0] == 1);  // both point into the node's two-element buffer array
}
