// Re-planning while TRACKING and engage from anywhere (ecu/route_plan.hpp) in the closed loop
// of route_loop.hpp: a route sent mid-drive is joined to the current reference at a point of
// zero curvature ahead of the vehicle; the reference is continuous there (position <= 1 mm,
// heading <= 1e-3 rad, curvature jump <= 1e-6 1/m, the same speed) and at the swap, and the
// tracking error stays below 1 cm through the join. A route received while the vehicle stands
// 90 or 180 degrees off its start gets a CC approach from the pose and is driven to its goal.
#include <cmath>
#include <cstdint>
#include <vector>

#include "route_loop.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using route_loop::Loop;
using route_loop::make_route;
using route_loop::Traj;

namespace {

/// Reference continuity between the old trajectory a (t = 0 at t0a_us) and the joined one b
/// (t = 0 at t_cut_us) at time t_us: position and heading differences.
struct Gap {
  double pos_m, psi_rad, kappa_per_m, speed_m_s;
};
Gap gap_at(const Traj& a, std::int64_t t0a_us, const Traj& b, std::int64_t t0b_us, std::int64_t t_us) {
  trajectory::TrajectorySample<double> sa, sb;
  (void)a.sample(1e-6 * static_cast<double>(t_us - t0a_us), sa);
  (void)b.sample(1e-6 * static_cast<double>(t_us - t0b_us), sb);
  return Gap{(sa.d.p_m - sb.d.p_m).norm(), std::fabs(m::wrap_pi(sa.psi_rad - sb.psi_rad)),
             std::fabs(sa.kappa_per_m - sb.kappa_per_m), std::fabs(sa.d.v_m_s.norm() - sb.d.v_m_s.norm())};
}

}  // namespace

TEST_GROUP(RouteJoin){};

namespace {

/// Drives route 1 from its start (at speed, tracking from the first step) for `periods`, sends
/// route 2, drives it to its goal and checks the join (file comment).
void join_case(const char* name, const std::vector<Pose2<double>>& r1, const std::vector<Pose2<double>>& r2,
               int periods, bool in_turn = false) {
  Loop l;
  l.hold_until_tracking = true;
  l.place(r1[0].x_m, r1[0].y_m, r1[0].psi_rad, 5.0);
  l.upload(make_route(1, r1));
  l.run(periods);
  for (int i = 0; in_turn && i < 2000; ++i) {  // on to the arc of a CC turn
    trajectory::TrajectorySample<double> smp;
    (void)l.node->active()->sample(1e-6 * static_cast<double>(l.t_us - l.ecu->trajectory_t0_us()), smp);
    if (std::fabs(smp.kappa_per_m) > 0.15) break;
    l.period();
  }
  CHECK(l.ecu->state() == ecu::SupervisorState::Tracking);
  const double settled_m = l.ecu->diagnostics().tracking_error_m;
  const Traj* a = l.node->active();
  const std::int64_t t0a = l.ecu->trajectory_t0_us();
  trajectory::TrajectorySample<double> at_upload;
  (void)a->sample(1e-6 * static_cast<double>(l.t_us - t0a), at_upload);
  l.upload(make_route(2, r2));
  const std::int64_t t_upload = l.t_us;
  double max_err = 0.0;
  std::int64_t t_swap = -1;
  for (int i = 0; i < 12000 && l.ecu->state() == ecu::SupervisorState::Tracking; ++i) {
    l.period();
    if (t_swap < 0 && l.node->active_route_id() == 2) t_swap = l.t_us;
    max_err = std::fmax(max_err, l.ecu->diagnostics().tracking_error_m);
  }
  CHECK(t_swap > 0);
  const Traj* b = l.node->active();
  CHECK(b != a);
  const ecu::PlannedRoute<double>& pr = l.node->active_plan();
  CHECK(pr.joined);
  // b's t = 0 is the cut (the step the message completed in): the ECU's reference time after the join.
  const std::int64_t t_cut = l.ecu->trajectory_t0_us();
  CHECK(t_cut > t_upload && t_cut < t_swap);
  const double v = b->speed_m_s();
  const std::int64_t t_join = t_cut + static_cast<std::int64_t>(std::llround(pr.join_s_m / v * 1e6));
  // At the swap and up to the join, b is a: compare them on the whole interval.
  Gap worst{0, 0, 0, 0};
  for (std::int64_t t = t_swap; t <= t_join; t += 1000) {
    const Gap g = gap_at(*a, t0a, *b, t_cut, t);
    worst.pos_m = std::fmax(worst.pos_m, g.pos_m);
    worst.psi_rad = std::fmax(worst.psi_rad, g.psi_rad);
    worst.kappa_per_m = std::fmax(worst.kappa_per_m, g.kappa_per_m);
    worst.speed_m_s = std::fmax(worst.speed_m_s, g.speed_m_s);
  }
  // Across the join itself, b before and after the join point.
  trajectory::TrajectorySample<double> before, after;
  const double tj_s = pr.join_s_m / v;
  (void)b->sample(tj_s - 1e-7, before);
  (void)b->sample(tj_s, after);
  const double jump_pos = (before.d.p_m - after.d.p_m).norm();
  const double jump_psi = std::fabs(m::wrap_pi(before.psi_rad - after.psi_rad));
  const double jump_kappa = std::fabs(before.kappa_per_m - after.kappa_per_m);
  const double jump_v = std::fabs(before.d.v_m_s.norm() - after.d.v_m_s.norm());
  UT_PRINT(StringFromFormat("join %s: kappa %.4f 1/m at the upload, error %.5f m; swap %.2f s after the upload, join point %.2f m ahead of the cut "
                            "(%.2f s after the swap) at (%.3f, %.3f); old vs joined reference from the swap to the join: "
                            "position %.2e m, heading %.2e rad, curvature %.2e 1/m, speed %.2e m/s; across the join "
                            "point: position %.2e m (in 0.1 us at %.1f m/s), heading %.2e rad, curvature %.2e 1/m, "
                            "speed %.2e m/s; max tracking error from the upload to the goal %.5f m",
                            name, at_upload.kappa_per_m, settled_m, 1e-6 * static_cast<double>(t_swap - t_upload), pr.join_s_m,
                            1e-6 * static_cast<double>(t_join - t_swap), pr.join_pose.x_m, pr.join_pose.y_m, worst.pos_m,
                            worst.psi_rad, worst.kappa_per_m, worst.speed_m_s, jump_pos, v, jump_psi, jump_kappa, jump_v,
                            max_err)
               .asCharString());
  CHECK(t_join > t_swap);
  CHECK(worst.pos_m <= 1e-3);
  CHECK(worst.psi_rad <= 1e-3);
  CHECK(worst.kappa_per_m <= 1e-6);
  CHECK(worst.speed_m_s <= 1e-9);
  CHECK(jump_pos <= 1e-3);
  CHECK(jump_psi <= 1e-3);
  CHECK(jump_kappa <= 1e-6);
  CHECK(jump_v <= 1e-9);
  DOUBLES_EQUAL(0.0, after.kappa_per_m, 1e-9);  // a zero-curvature join
  CHECK(max_err < 0.01);
  CHECK(l.ecu->reason() == ecu::Reason::TrajectoryComplete);
  const double goal_d = std::hypot(l.plant.state().x_m - r2.back().x_m, l.plant.state().y_m - r2.back().y_m);
  CHECK(goal_d < 0.08);  // one 10 ms period at 5 m/s after TRAJECTORY_COMPLETE
}

}  // namespace

TEST(RouteJoin, OnALineTheErrorStaysBelow1cm) {
  // Route 2 leaves the line: a left turn onto a line 12 m to the side, then a right turn.
  join_case("on a line", {{0, 0, 0}, {300, 0, 0}}, {{60, 0, 0}, {110, 12, 0.6}, {170, 20, 0}, {240, 20, 0}}, 1000);
}

TEST(RouteJoin, InATurnTheJoinWaitsForZeroCurvature) {
  // Sent on the arc of a CC turn of route 1 (kappa 0.2): joined where that turn ends (kappa = 0).
  join_case("in a turn", {{0, 0, 0}, {60, 20, 0.8}, {120, 20, -0.5}, {300, 0, 0}},
            {{100, 45, 0.3}, {160, 50, 0}, {220, 30, -0.7}}, 500, true);
}

namespace {

/// A profiled route from rest that stops on its goal (STOP_AT_END), cruise 3 m/s.
route::RouteRaw profiled_route(std::uint16_t id, const std::vector<Pose2<double>>& wps) {
  route::RouteRaw r = make_route(id, wps, 3.0);
  r.flags = route::kFlagProfile | route::kFlagStopAtEnd;
  r.v_start_mm_s = 0;
  r.accel_max_mm_s2 = 1500;
  r.decel_max_mm_s2 = 2000;
  r.jerk_max_mm_s3 = 2000;
  r.lat_accel_max_mm_s2 = 2000;
  return r;
}

struct EngageOutcome {
  bool approach{false};
  bool goal_reached{false};
  ecu::Reason reason{ecu::Reason::None};
  double goal_m{0}, max_error_m{0}, approach_m{0};
};

/// The vehicle stands at the route's first waypoint turned by off_rad; the route arrives in
/// INIT/READY, the driver engages, the loop runs until the ECU leaves TRACKING.
EngageOutcome engage_case(double off_rad, bool from_anywhere) {
  Loop l;
  ecu::RouteNodeConfig<double> nc;
  nc.plan.engage_from_anywhere = from_anywhere;
  CHECK(l.node->configure(nc, l.auth, l.store) == Status::Ok);
  l.node->adopt(nullptr);
  const std::vector<Pose2<double>> wps = {{0, 0, 0}, {40, 0, 0}, {70, 10, 0.5}};
  l.place(0, 0, off_rad);
  l.run(5);  // the pose is known before the route arrives
  l.upload(profiled_route(5, wps));
  EngageOutcome o;
  bool tracked = false;
  for (int i = 0; i < 9000; ++i) {
    l.period();
    if (l.ecu->state() == ecu::SupervisorState::Tracking) tracked = true;
    if (tracked && l.ecu->state() != ecu::SupervisorState::Tracking) break;
  }
  o.approach = l.node->active_plan().approach;
  o.approach_m = l.node->active_plan().route_start_s_m;
  o.reason = l.ecu->reason();
  o.goal_reached = l.ecu->reason() == ecu::Reason::GoalReached;
  o.goal_m = std::hypot(l.plant.state().x_m - wps.back().x_m, l.plant.state().y_m - wps.back().y_m);
  o.max_error_m = l.max_error_m;
  UT_PRINT(StringFromFormat("engage %.0f deg off, engage_from_anywhere %d: approach %d (%.2f m), ended %s, %.4f m from "
                            "the goal, max tracking error %.4f m",
                            off_rad * 180.0 / 3.14159265358979, from_anywhere ? 1 : 0, o.approach ? 1 : 0, o.approach_m,
                            ecu::to_string(o.reason), o.goal_m, o.max_error_m)
               .asCharString());
  return o;
}

}  // namespace

TEST(RouteJoin, EngageFromAnywhere90And180DegreesOff) {
  for (const double off : {0.5 * 3.14159265358979, 3.14159265358979}) {
    const EngageOutcome o = engage_case(off, true);
    CHECK(o.approach);
    CHECK(o.goal_reached);
    CHECK(o.goal_m < 0.02);
    CHECK(o.max_error_m < 0.05);
  }
  // On the start: no approach.
  const EngageOutcome on = engage_case(0.0, true);
  CHECK(!on.approach);
  CHECK(on.goal_reached);
  // Without the approach the tracker alone starts 180 degrees off: it leaves the proven region
  // and trips (TRACKER_ERROR measured), the case engage from anywhere is for.
  const EngageOutcome raw = engage_case(3.14159265358979, false);
  CHECK(!raw.approach);
  CHECK(!raw.goal_reached);
}
