// The ECU's route channel (ecu/route_node.hpp) in the closed loop of route_loop.hpp: a route
// uploaded over ISO-TP in INIT is verified (AES-128-CMAC, freshness), planned outside the step,
// swapped in at a step boundary and driven to its goal; ROUTE_STATUS answers every message and
// repeats every 100 ms; every bad route is rejected with its code, changes nothing, and the
// command frames of a run with bad routes injected are bit-identical to the run without.
#include <cstdint>
#include <cstdio>
#include <vector>

#include "route_loop.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using route_loop::Loop;
using route_loop::make_route;

namespace {

const std::vector<Pose2<double>> kPaper = {{0, 0, 0}, {30, 5, -2.3562}, {50, 0, 0.7854}};

}  // namespace

TEST_GROUP(RouteNode){};

TEST(RouteNode, RouteAcceptedInInitIsDrivenToItsGoal) {
  Loop l;
  l.place(0, 0, 0);
  l.run(30);
  CHECK(l.ecu->state() == ecu::SupervisorState::Init);  // no route: waits in INIT
  CHECK(!l.route_status.empty());
  CHECK_EQUAL(0, l.last_status().active_id);
  l.upload(make_route(42, kPaper, 2.0));
  l.run(3);  // FF -> FC, the CFs, the swap at the next step boundary
  CHECK_EQUAL(1U, l.answers.size());
  const Loop::StatusValues a = Loop::decode_status(l.answers.at(0));
  CHECK_EQUAL(static_cast<int>(route::RouteResult::Accepted), a.result);
  CHECK_EQUAL(42, a.route_id);
  CHECK_EQUAL(42, a.active_id);
  CHECK_EQUAL(42, l.node->active_route_id());
  CHECK_EQUAL(42, l.node->active_route().route_id);  // the route as received
  CHECK_EQUAL(static_cast<int>(kPaper.size()), static_cast<int>(l.node->active_route().n_waypoints));
  CHECK_EQUAL(2000, static_cast<int>(l.node->active_route().speed_mm_s));
  CHECK_EQUAL(1U, l.store.value);  // freshness persisted when applied
  CHECK_EQUAL(1U, l.node->last_freshness());
  CHECK(!l.node->active_plan().approach);  // the vehicle stands on the route's start
  int max_progress = 0;
  bool tracked = false;
  for (int i = 0; i < 6000 && !(tracked && l.ecu->state() != ecu::SupervisorState::Tracking); ++i) {
    l.period();
    tracked = tracked || l.ecu->state() == ecu::SupervisorState::Tracking;
    max_progress = std::max(max_progress, l.last_status().progress);
  }
  CHECK(tracked);
  CHECK(l.ecu->reason() == ecu::Reason::TrajectoryComplete);
  const Pose2<double> goal = kPaper.back();
  const double d = std::hypot(l.plant.state().x_m - goal.x_m, l.plant.state().y_m - goal.y_m);
  UT_PRINT(StringFromFormat("route 42 driven from rest at 2 m/s: max tracking error %.4f m, %.3f m from the goal "
                            "at TRAJECTORY_COMPLETE, progress %d/200", l.max_error_m, d, max_progress)
               .asCharString());
  CHECK(d < 0.05);
  CHECK(max_progress >= 199);
  CHECK_EQUAL(1U, l.node->statistics().accepted);
  CHECK_EQUAL(0U, l.node->statistics().answers_dropped);
}

TEST(RouteNode, StatusEvery100msWithCounterAndCrc) {
  Loop l;
  l.place(0, 0, 0);
  l.run(100);  // 1 s
  CHECK(l.route_status.size() >= 10 && l.route_status.size() <= 11);
  for (std::size_t i = 0; i < l.route_status.size(); ++i) {
    CHECK(can::crc_ok(l.route_status[i]));
    CHECK_EQUAL(static_cast<unsigned>(i % 16), static_cast<unsigned>(can::alive_counter(l.route_status[i])));
  }
  CHECK_EQUAL(0, l.last_status().route_id);
  CHECK_EQUAL(0, l.last_status().active_id);
}

TEST(RouteNode, ReadyRouteReplacesTheOldOne) {
  Loop l(&kPaper);
  l.auto_engage = false;
  l.place(0, 0, 0);
  l.run(10);
  CHECK(l.ecu->state() == ecu::SupervisorState::Ready);
  CHECK(l.node->active() == l.start_up.get());
  l.upload(make_route(7, {{0, 0, 0}, {40, 0, 0}}));
  l.run(3);
  CHECK_EQUAL(7, l.node->active_route_id());
  CHECK(l.ecu->trajectory() == l.node->active());
  CHECK(l.ecu->state() == ecu::SupervisorState::Ready);
  DOUBLES_EQUAL(40.0, l.node->active()->length_m(), 1e-9);
  l.upload(make_route(8, {{0, 0, 0}, {60, 0, 0}}));
  l.run(3);
  CHECK_EQUAL(8, l.node->active_route_id());
  DOUBLES_EQUAL(60.0, l.node->active()->length_m(), 1e-9);
  CHECK_EQUAL(2U, l.store.value);
}

namespace {

/// One bad input of the rejection table: what is sent, and the code expected.
struct BadInput {
  const char* name;
  route::RouteResult expect;
};

/// Drives route 1 (a straight line at 5 m/s from the vehicle's pose) and, if inject, sends the
/// bad inputs one by one while TRACKING; returns the loop (commands, statuses) for comparison.
std::unique_ptr<Loop> drive_with_bad_routes(bool inject, std::vector<route::RouteResult>* got) {
  auto l = std::make_unique<Loop>();
  l->place(0, 0, 0, 5.0);
  l->upload(make_route(1, {{0, 0, 0}, {400, 0, 0}}));
  const std::vector<std::uint8_t> first = l->message(make_route(1, {{0, 0, 0}, {400, 0, 0}}), 1);
  l->run(20);
  CHECK(l->ecu->state() == ecu::SupervisorState::Tracking);
  const route::RouteRaw good = make_route(9, {{100, 3, 0}, {300, 0, 0}});
  for (int k = 0; k < 13; ++k) {
    if (inject) {
      const std::size_t before = l->answers.size();
      const std::uint32_t stored = static_cast<std::uint32_t>(l->store.value);
      std::vector<std::uint8_t> m = l->message(good, l->freshness + 1);
      switch (k) {
        case 0: m[30] ^= 0x01; break;                                     // BAD_CRC: a waypoint byte
        case 1: m[m.size() - 1] ^= 0x80; break;                           // AUTH_FAILED: the tag
        case 2: m = first; break;                                         // REPLAYED: route 1 again
        case 3: m.pop_back(); break;                                      // BAD_LENGTH: truncated
        case 4: {                                                         // TOO_MANY_WAYPOINTS: 17
          route::RouteRaw r = good;
          route::WaypointRaw w[17];
          for (int i = 0; i < 17; ++i) w[i] = route::WaypointRaw{100000 + 10000 * i, 0, 0, 0, 0};
          m.assign(route::message_size(17), 0);
          (void)route::detail::write_message(r, w, 17, l->freshness + 1, m.data(), m.size());
          (void)route::seal_route(m.data(), m.size(), l->auth, l->secoc);
          break;
        }
        case 5: {                                                         // OUT_OF_RANGE: "not available" x
          route::RouteRaw r = good;
          r.waypoints[1].x_mm = INT32_MIN;
          m.assign(route::message_size(2), 0);
          (void)route::detail::write_message(r, r.waypoints.data(), 2, l->freshness + 1, m.data(), m.size());
          (void)route::seal_route(m.data(), m.size(), l->auth, l->secoc);
          break;
        }
        case 6: m = l->message(make_route(9, {{100, 3, 0}, {300, 0, 0}}, 60.0), l->freshness + 1); break;  // 60 m/s
        case 7: m = l->message(make_route(9, {{100, 3, 0}, {300, 0, 0}}, 3.0), l->freshness + 1); break;   // INFEASIBLE: speed step
        case 8: m[0] = 2; break;                                          // BAD_VERSION (CRC covers it: BAD_VERSION first)
        case 9: l->drop_next_cf = true; break;                            // TRANSPORT_ERROR: sequence error
        case 10: l->stall_upload = true; break;                           // TRANSPORT_ERROR: sender stops (N_Cr)
        case 11: {                                                        // BUSY: a second message while one is pending
          l->plan_each_step = false;
          std::vector<std::uint8_t> pending = m;
          pending[30] ^= 0x01;  // (itself BAD_CRC once planned, so that nothing changes)
          l->node->submit(pending.data(), pending.size(), l->t_us);
          break;
        }
        case 12: m.resize(20); break;                                     // BAD_LENGTH: shorter than a header
      }
      l->upload_bytes(m.data(), m.size());
      l->run(k == 10 ? 110 : 3);
      l->stall_upload = false;
      if (k == 11) {
        l->plan_each_step = true;  // the pending one is checked now (BAD_CRC)
        l->run(2);
      }
      CHECK_TEXT(l->answers.size() > before, StringFromFormat("bad input %d: no answer", k).asCharString());
      if (l->answers.size() > before) got->push_back(static_cast<route::RouteResult>(Loop::decode_status(l->answers[before]).result));
      CHECK_EQUAL(1, l->node->active_route_id());  // the old route keeps running
      CHECK_EQUAL(stored, l->store.value);
      CHECK(l->ecu->state() == ecu::SupervisorState::Tracking);
    } else {
      l->run(k == 10 ? 110 : (k == 11 ? 5 : 3));
    }
  }
  l->run(50);
  return l;
}

}  // namespace

TEST(RouteNode, BadRoutesAreRejectedWithTheirCodeAndChangeNoCommandFrame) {
  std::vector<route::RouteResult> got;
  const std::unique_ptr<Loop> ref = drive_with_bad_routes(false, &got);
  const std::unique_ptr<Loop> bad = drive_with_bad_routes(true, &got);
  const route::RouteResult want[13] = {
      route::RouteResult::BadCrc,           route::RouteResult::AuthFailed,     route::RouteResult::Replayed,
      route::RouteResult::BadLength,        route::RouteResult::TooManyWaypoints, route::RouteResult::OutOfRange,
      route::RouteResult::OutOfRange,       route::RouteResult::Infeasible,     route::RouteResult::BadVersion,
      route::RouteResult::TransportError,   route::RouteResult::TransportError, route::RouteResult::Busy,
      route::RouteResult::BadLength};
  CHECK_EQUAL(13U, got.size());
  for (std::size_t i = 0; i < got.size() && i < 13; ++i) {
    UT_PRINT(StringFromFormat("bad input %zu: %s", i, route::to_string(got[i])).asCharString());
    CHECK_EQUAL(static_cast<int>(want[i]), static_cast<int>(got[i]));
  }
  CHECK_EQUAL(ref->commands.size(), bad->commands.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ref->commands.size() && i < bad->commands.size(); ++i) {
    const can::Frame& a = ref->commands[i];
    const can::Frame& b = bad->commands[i];
    bool same = a.id == b.id && a.len == b.len;
    for (std::size_t j = 0; j < 8; ++j) same = same && a.data[j] == b.data[j];
    differ += same ? 0 : 1;
  }
  CHECK_EQUAL(0U, differ);
  CHECK(ref->commands.size() > 400);  // 221 periods, STEERING_CMD + ACCEL_CMD each
}
