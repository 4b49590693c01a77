// The route channel and the route planner piece by piece (ecu/route_node.hpp,
// ecu/route_plan.hpp), against a scripted ECU (FakeApp: state, pose, reference time, the
// outcome of load/join) and a scripted authenticator: every refusal and every branch of the
// swap, the answer queue, the status frame, and the planner's join cases (lead-in line,
// run-out line, clothoid ends, capacity).
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "route_node_rig.hpp"  // last: includes CppUTest/TestHarness.h

using namespace ztrack;
using namespace route_rig;

namespace {


const std::vector<Pose2<double>> kLine = {{0, 0, 0}, {50, 0, 0}};

}  // namespace

TEST_GROUP(RouteUnits){};

TEST(RouteUnits, ConfigureRefusesBadParametersAndFailsClosedOnTheStore) {
  FakeAuth auth;
  MemStore store;
  auto node = std::make_unique<Node>();
  ecu::RouteNodeConfig<double> c;
  c.status_period_us = 0;
  CHECK(node->configure(c, auth, store) == Status::InvalidArgument);
  c = ecu::RouteNodeConfig<double>{};
  c.plan.on_start_max_m = 0;
  CHECK(node->configure(c, auth, store) == Status::InvalidArgument);
  c = ecu::RouteNodeConfig<double>{};
  c.isotp.fc_id = c.isotp.rx_id;
  CHECK(node->configure(c, auth, store) == Status::InvalidArgument);
  // unconfigured: every call is inert
  FakeApp app;
  can::Frame f{};
  f.id = ecu::kRouteRequestId;
  f.len = 8;
  CHECK(!node->on_frame(f, 0));
  node->poll(0);
  node->submit(nullptr, 0, 0);
  node->begin_step(app, 0);
  node->end_step(app, 0);
  can::Frame tx[Node::kMaxTxPerStep];
  CHECK_EQUAL(0U, node->transmit(0, tx, Node::kMaxTxPerStep));
  CHECK(!node->plan_pending());
  // a store never provisioned, or holding more than 32 bits: SECURITY_UNAVAILABLE
  store.provisioned = false;
  CHECK(node->configure(ecu::RouteNodeConfig<double>{}, auth, store) == Status::Ok);
  CHECK(!node->security_available());
  store.provisioned = true;
  store.value = 0x100000000ULL;
  CHECK(node->configure(ecu::RouteNodeConfig<double>{}, auth, store) == Status::Ok);
  CHECK(!node->security_available());
  store.value = 0xFFFFFFFFULL;  // the largest 32-bit counter is still a counter
  CHECK(node->configure(ecu::RouteNodeConfig<double>{}, auth, store) == Status::Ok);
  CHECK(node->security_available());
  CHECK_EQUAL(0xFFFFFFFFU, node->last_freshness());
  CHECK_EQUAL(0U, node->transmit(0, nullptr, 4));
  // documented defaults (docs/routes.md): ROUTE_STATUS every 100 ms; per step at most the
  // flow control, the answers queued and one periodic status
  CHECK_EQUAL(100000, ecu::RouteNodeConfig<double>{}.status_period_us);
  CHECK_EQUAL(4U, Node::kAnswerQueue);
  CHECK_EQUAL(6U, Node::kMaxTxPerStep);
  // planner thresholds
  ecu::RoutePlanConfig<double> p;
  CHECK(ecu::valid(p));
  p.join_lead_s = 0;  // >= 0: a join at the distance floor alone
  CHECK(ecu::valid(p));
  p = {};
  p.on_start_max_rad = -1;
  CHECK(!ecu::valid(p));
  p.on_start_max_rad = 0;  // > 0
  CHECK(!ecu::valid(p));
  p = {};
  p.join_lead_s = -1;
  CHECK(!ecu::valid(p));
  p = {};
  p.join_lead_min_m = 0;
  CHECK(!ecu::valid(p));
  ecu::RoutePlanner<double, Traj> pl;
  CHECK(pl.configure(p) == Status::InvalidArgument);
}

TEST(RouteUnits, SecurityUnavailableAndAFailingStoreApplyNothing) {
  Rig r;
  r.store.provisioned = false;
  CHECK(r.node->configure(ecu::RouteNodeConfig<double>{}, r.auth, r.store) == Status::Ok);
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::SecurityUnavailable), static_cast<int>(r.last_answer()));
  CHECK_EQUAL(0, r.app.loads);
  r.store.provisioned = true;
  r.store.fail_store = true;
  CHECK(r.node->configure(ecu::RouteNodeConfig<double>{}, r.auth, r.store) == Status::Ok);
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::SecurityUnavailable), static_cast<int>(r.last_answer()));
  CHECK_EQUAL(0, r.app.loads);
  CHECK_EQUAL(0U, r.node->last_freshness());
  // the authenticator without a key: SECURITY_UNAVAILABLE; a bad tag: AUTH_FAILED
  r.store.fail_store = false;
  r.auth.verdict = Status::NotReady;
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::SecurityUnavailable), static_cast<int>(r.last_answer()));
  r.auth.verdict = Status::CorruptInput;
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::AuthFailed), static_cast<int>(r.last_answer()));
  r.auth.verdict = Status::Ok;
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::Accepted), static_cast<int>(r.last_answer()));
  CHECK_EQUAL(1U, r.node->last_freshness());
  CHECK_EQUAL(1, r.app.loads);
}

TEST(RouteUnits, SubmissionRefusals) {
  Rig r;
  r.node->submit(nullptr, 0, r.t);  // no message
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::BadLength), static_cast<int>(r.last_answer()));
  CHECK_EQUAL(0, r.node->last_route_id());
  std::vector<std::uint8_t> big(400, 0);
  big[2] = 7;
  r.send(big);  // longer than the node's buffer (300)
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::TransportError), static_cast<int>(r.last_answer()));
  CHECK_EQUAL(7, r.node->last_route_id());
  const std::uint8_t three[3] = {1, 0, 9};
  r.node->submit(three, 3, r.t);  // too short to carry a route id: checked (BAD_LENGTH)
  r.period();
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::BadLength), static_cast<int>(r.last_answer()));
  CHECK_EQUAL(0, r.node->last_route_id());
  r.app.st = ecu::SupervisorState::SafeStop;
  r.period();
  r.send(encode(make_route(3, kLine), 1));  // SAFE_STOP: BUSY
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::Busy), static_cast<int>(r.last_answer()));
  CHECK_EQUAL(3, r.node->last_route_id());
  // more answers than the queue holds between two transmits: the surplus is counted, not sent
  for (int i = 0; i < 6; ++i) r.node->report_transport_error();
  CHECK_EQUAL(2U, r.node->statistics().answers_dropped);
  const std::size_t before = r.out.size();
  r.period();
  CHECK_EQUAL(before + 4U, r.out.size());  // 4 answers (the periodic one is due later)
  CHECK_EQUAL(static_cast<int>(route::RouteResult::TransportError), static_cast<int>(r.last_answer()));
  // transmit with room for one frame at a time
  r.node->report_transport_error();
  r.node->report_transport_error();
  can::Frame one[1];
  CHECK_EQUAL(1U, r.node->transmit(r.t, one, 1));
  CHECK_EQUAL(1U, r.node->transmit(r.t, one, 1));
  CHECK(can::crc_ok(one[0]));
}

TEST(RouteUnits, TheSwapChecksTheStateAtTheStepBoundary) {
  Rig r;
  // planned in READY, but the ECU is TRACKING at the boundary: BUSY, nothing loaded
  CHECK(!r.node->work_pending());
  r.send(encode(make_route(3, kLine), 1));
  CHECK(r.node->work_pending());  // the platform's wake-up test for its planning thread
  (void)r.node->plan_pending();
  CHECK(!r.node->work_pending());
  r.app.st = ecu::SupervisorState::Tracking;
  r.period(false);
  CHECK_EQUAL(static_cast<int>(route::RouteResult::Busy), static_cast<int>(r.last_answer()));
  CHECK_EQUAL(0, r.app.loads);
  CHECK_EQUAL(1U, r.store.value);  // its counter value is used up
  // load refused by the ECU: BUSY
  r.app.st = ecu::SupervisorState::Ready;
  r.period(false);
  r.app.load_result = Status::NotReady;
  r.send(encode(make_route(3, kLine), 2));
  r.period();
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::Busy), static_cast<int>(r.last_answer()));
  r.app.load_result = Status::Ok;
  r.send(encode(make_route(4, kLine), 3));
  r.period();
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::Accepted), static_cast<int>(r.last_answer()));
  CHECK_EQUAL(4, r.node->active_route_id());
  CHECK(r.app.loaded == r.node->active());
  // TRACKING on it: progress along it, then a join
  r.app.st = ecu::SupervisorState::Tracking;
  r.app.t0 = r.t;
  for (int i = 0; i < 100; ++i) r.period();  // 1 s at 5 m/s: 5 m of 50
  CHECK(r.node->progress_raw() >= 19 && r.node->progress_raw() <= 21);
  r.send(encode(make_route(5, {{20, 0, 0}, {80, 0, 0}}), 4));
  (void)r.node->plan_pending();
  r.app.t0 += 1;  // re-engaged meanwhile: BUSY
  r.period(false);
  CHECK_EQUAL(static_cast<int>(route::RouteResult::Busy), static_cast<int>(r.last_answer()));
  r.app.t0 -= 1;
  r.send(encode(make_route(5, {{20, 0, 0}, {80, 0, 0}}), 5));
  (void)r.node->plan_pending();
  r.t += 3000000;  // the boundary comes after the join point: BUSY
  r.period(false);
  CHECK_EQUAL(static_cast<int>(route::RouteResult::Busy), static_cast<int>(r.last_answer()));
  r.t -= 3000000;
  r.app.join_result = Status::NotReady;
  r.send(encode(make_route(5, {{20, 0, 0}, {80, 0, 0}}), 6));
  r.period();
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::Busy), static_cast<int>(r.last_answer()));
  r.app.join_result = Status::Ok;
  r.send(encode(make_route(5, {{20, 0, 0}, {80, 0, 0}}), 7));
  r.period();
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::Accepted), static_cast<int>(r.last_answer()));
  CHECK_EQUAL(5, r.node->active_route_id());
  CHECK_EQUAL(2, r.app.joins);  // the refused one and this one
  CHECK(r.node->active_plan().joined);
}

TEST(RouteUnits, EngageFromAnywhereReplansWhileTheVehicleWaits) {
  Rig r;
  r.app.meas = FakeApp::Meas{0, 0, 0};
  r.send(encode(make_route(3, kLine), 1));
  r.period();
  r.period();
  CHECK(!r.node->active_plan().approach);
  CHECK_EQUAL(0U, r.node->statistics().approaches);
  // the vehicle is moved off the route's start while READY: one approach is planned
  r.app.meas = FakeApp::Meas{-10, 5, 1.0};
  r.period();
  r.period();
  CHECK_EQUAL(1U, r.node->statistics().approaches);
  CHECK(r.node->active_plan().approach);
  DOUBLES_EQUAL(-10.0, r.node->active()->path()[0].start.x_m, 1e-12);
  // the route proper begins after the approach, at least the straight distance to its start
  CHECK(r.node->active_plan().route_start_s_m >= std::hypot(10.0, 5.0));
  DOUBLES_EQUAL(0.0, r.node->active_plan().join_s_m, 0.0);
  r.period();
  CHECK_EQUAL(1U, r.node->statistics().approaches);  // on the approach's start: nothing more
  // a pose that is not finite: no approach
  r.app.meas = FakeApp::Meas{NAN, 5, 1.0};
  r.period();
  r.period();
  r.period();
  CHECK_EQUAL(1U, r.node->statistics().approaches);
  // a stale pose: no approach
  r.app.meas = FakeApp::Meas{30, 30, 0};
  r.app.diag.pose_fresh = false;
  r.period();
  r.period();
  CHECK_EQUAL(1U, r.node->statistics().approaches);
}

// The first approach attempt is planned from any pose, the origin included (no attempt is
// remembered before the first one).
TEST(RouteUnits, FirstApproachIsPlannedFromTheOrigin) {
  Rig r;
  r.app.meas = FakeApp::Meas{0, 0, 0};
  r.send(encode(make_route(4, {{10, 0, 0}, {60, 0, 0}}), 1));
  r.period();
  r.period();
  CHECK_EQUAL(static_cast<int>(route::RouteResult::Accepted), static_cast<int>(r.last_answer()));
  r.period();
  r.period();
  CHECK_EQUAL(1U, r.node->statistics().approaches);
  CHECK(r.node->active_plan().approach);
}

TEST(RouteUnits, IsoTpErrorsAreTransportErrors) {
  Rig r;
  const std::vector<std::uint8_t> m = encode(make_route(3, kLine), 1);
  isotp::Sender<512> tx;
  start_route_sender(tx, m, r.t);
  can::Frame f;
  CHECK(tx.next_frame(r.t, f));
  CHECK(r.node->on_frame(f, r.t));  // FF: a flow control is due
  can::Frame out[Node::kMaxTxPerStep];
  const std::size_t n = r.node->transmit(r.t, out, Node::kMaxTxPerStep);
  CHECK(n >= 1);
  CHECK_EQUAL(ecu::kRouteFlowControlId, out[0].id);
  CHECK(tx.on_frame(out[0], r.t));
  // a first frame interrupting the reception: TRANSPORT_ERROR, the next one is received
  CHECK(r.node->on_frame(f, r.t));
  CHECK_EQUAL(1U, r.node->statistics().transport_errors);
  // stray consecutive frames: counted by the receiver only
  can::Frame cf{};
  cf.id = ecu::kRouteRequestId;
  cf.len = 8;
  cf.data[0] = 0x25;
  const std::uint32_t errs = r.node->statistics().transport_errors;
  CHECK(r.node->on_frame(cf, r.t));  // wrong SN: a sequence error
  CHECK(r.node->on_frame(cf, r.t));  // no reception: unexpected, not answered
  CHECK_EQUAL(errs + 1U, r.node->statistics().transport_errors);
  // another id is not consumed; N_Cr expiry is answered
  can::Frame other{};
  other.id = 0x123;
  CHECK(!r.node->on_frame(other, r.t));
  CHECK(r.node->on_frame(f, r.t));
  r.node->poll(r.t + 2000000);
  CHECK_EQUAL(errs + 2U, r.node->statistics().transport_errors);
  CHECK(r.node->isotp_statistics().timeouts == 1U);
}

TEST(RouteUnits, PlannerCases) {
  auto pl = std::make_unique<ecu::RoutePlanner<double, Traj>>();
  CHECK(pl->configure(ecu::RoutePlanConfig<double>{}) == Status::Ok);
  auto a = std::make_unique<Traj>();
  auto b = std::make_unique<Traj>();
  ecu::PlannedRoute<double> info;
  // speed caps and reverse flags
  route::RouteRaw r = make_route(1, {{0, 0, 0}, {30, 0, 0}, {60, 0, 0}});
  r.waypoints[1].speed_cap_mm_s = 2000;
  r.waypoints[2].speed_cap_mm_s = 4000;
  DOUBLES_EQUAL(2.0, ecu::route_speed_m_s<double>(r), 1e-12);
  CHECK(!ecu::has_reverse(r));
  CHECK(pl->plan(r, nullptr, *a, info) == route::RouteResult::Accepted);
  DOUBLES_EQUAL(2.0, a->speed_m_s(), 1e-12);
  DOUBLES_EQUAL(30.0, static_cast<double>(info.duration_us) * 1e-6, 1e-5);
  // a reverse waypoint: CC-Reeds-Shepp legs, which a constant speed cannot drive (INFEASIBLE) ...
  route::RouteRaw rv = make_route(2, {{0, 0, 0}, {-20, 0, 0}});
  rv.waypoints[1].flags = route::kWaypointReverse;
  CHECK(ecu::has_reverse(rv));
  CHECK(pl->plan(rv, nullptr, *b, info) == route::RouteResult::Infeasible);
  CHECK(!b->ready());
  // ... and a profile can (stop at the end: open-ended duration, GOAL_REACHED ends it)
  rv.flags = route::kFlagProfile | route::kFlagStopAtEnd;
  rv.accel_max_mm_s2 = rv.decel_max_mm_s2 = rv.jerk_max_mm_s3 = rv.lat_accel_max_mm_s2 = 1000;
  CHECK(pl->plan(rv, nullptr, *b, info) == route::RouteResult::Accepted);
  CHECK_EQUAL(0, info.duration_us);
  CHECK(b->profiled());
  // joins that are not possible
  CHECK(pl->plan_join(*b, 1.0, r, *a, info) == route::RouteResult::Infeasible);  // current is profiled
  auto c = std::make_unique<Traj>();
  CHECK(pl->plan_join(*c, 1.0, r, *a, info) == route::RouteResult::Infeasible);  // current not built
  CHECK(pl->plan(make_route(1, kLine), nullptr, *c, info) == route::RouteResult::Accepted);
  CHECK(pl->plan_join(*c, 1.0, rv, *a, info) == route::RouteResult::Infeasible);  // route profiled
  route::RouteRaw rv2 = make_route(2, {{0, 0, 0}, {-20, 0, 0}});
  rv2.waypoints[1].flags = route::kWaypointReverse;
  CHECK(pl->plan_join(*c, 1.0, rv2, *a, info) == route::RouteResult::Infeasible);  // route reverses
  CHECK(pl->plan_join(*c, NAN, make_route(2, kLine), *a, info) == route::RouteResult::Infeasible);  // bad cut
  // join cases on the 50 m line at 5 m/s: in the lead-in before its start, and both ways past its end
  CHECK(pl->plan_join(*c, -3.0, make_route(2, {{-5, 0, 0}, {100, 0, 0}}), *a, info) == route::RouteResult::Accepted);
  DOUBLES_EQUAL(5.0, info.join_s_m, 1e-9);  // on the lead-in line (s from -15 to -10)
  CHECK(pl->plan_join(*c, -0.5, make_route(2, {{0, 0, 0}, {100, 0, 0}}), *a, info) == route::RouteResult::Accepted);
  DOUBLES_EQUAL(5.0, info.join_s_m, 1e-9);  // past the start: lead-in + the line
  CHECK(pl->plan_join(*c, 9.5, make_route(2, {{70, 0, 0}, {100, 0, 0}}), *a, info) == route::RouteResult::Accepted);
  DOUBLES_EQUAL(5.0, info.join_s_m, 1e-9);  // from the line onto its run-out
  CHECK(pl->plan_join(*c, 12.0, make_route(2, {{70, 0, 0}, {100, 0, 0}}), *a, info) == route::RouteResult::Accepted);
  DOUBLES_EQUAL(5.0, info.join_s_m, 1e-9);  // on the run-out
  DOUBLES_EQUAL(65.0, info.join_pose.x_m, 1e-9);
  // no waypoint ahead of the join point: the goal is joined
  CHECK(pl->plan_join(*c, 1.0, make_route(2, {{0, 0, 0}, {-40, 30, 3.0}}), *a, info) == route::RouteResult::Accepted);
  // inside a CC turn: the join is where the turn's last clothoid ends at kappa 0
  auto turn = std::make_unique<Traj>();
  CHECK(pl->plan(make_route(1, {{0, 0, 0}, {30, 30, 1.5708}}), nullptr, *turn, info) == route::RouteResult::Accepted);
  CHECK(pl->plan_join(*turn, 0.2, make_route(2, {{40, 40, 1.5708}, {40, 90, 1.5708}}), *a, info) ==
        route::RouteResult::Accepted);
  // limits the planner refuses; over the capacity of a small trajectory
  route::RouteRaw bad = make_route(1, kLine);
  bad.sigma_max_1e6_per_m2 = 10000000;
  bad.kappa_max_1e6_per_m = 10000000;
  (void)pl->plan(bad, nullptr, *a, info);
  auto small_pl = std::make_unique<ecu::RoutePlanner<double, Small>>();
  CHECK(small_pl->configure(ecu::RoutePlanConfig<double>{}) == Status::Ok);
  auto s1 = std::make_unique<Small>();
  auto s2 = std::make_unique<Small>();
  ecu::PlannedRoute<double> si;
  CHECK(small_pl->plan(make_route(1, {{0, 0, 0}, {30, 30, 1.5708}}), nullptr, *s1, si) == route::RouteResult::Infeasible);
  CHECK(small_pl->plan(make_route(1, {{0, 0, 0}, {30, 0, 0}}), nullptr, *s1, si) == route::RouteResult::Accepted);
  CHECK(small_pl->plan_join(*s1, 1.0, make_route(2, {{30, 10, 0}, {60, 10, 0}}), *s2, si) ==
        route::RouteResult::Infeasible);  // kept line + the join's CC turns exceed 3 segments
}

TEST(RouteUnits, EcuAppJoinHookRefusesOutsideTracking) {
  route_loop::Loop l;
  const route_loop::Traj* none = l.ecu->trajectory();
  CHECK(none == nullptr);
  route_loop::Traj t;
  CHECK(l.ecu->join_trajectory(t, 0, -1) == Status::InvalidArgument);
  CHECK(l.ecu->join_trajectory(t, 0, 0) == Status::NotReady);  // INIT: load_trajectory is the way
  CHECK(l.ecu->trajectory() == nullptr);
}
