// The route channel's test rig shared by test_route_units.cpp and test_route_node_edges.cpp:
// a scripted authenticator (FakeAuth) and ECU (FakeApp: state, pose, reference time, the outcome
// of load/join), the node type, a message encoder, an ISO-TP sender towards the node, and Rig
// (one step boundary + transmit per period). Include it last, in place of CppUTest/TestHarness.h
// (it includes that, for CHECK).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "route_loop.hpp"
#include "ztrack/isotp/isotp_tx.hpp"
#include "ztrack/ecu/route_node.hpp"
#include "ztrack/ecu/route_plan.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

namespace route_rig {
using namespace ztrack;
using route_loop::make_route;
using route_loop::MemStore;

using Traj = trajectory::CcTrajectory<double, 64, trajectory::profile_capacity(64)>;
using Small = trajectory::CcTrajectory<double, 3>;

/// The authenticator's verdict, scripted.
struct FakeAuth {
  Status verdict{Status::Ok};
  Status verify(std::uint8_t, const route::ConstBytes*, std::size_t, const std::uint8_t*, std::size_t) const {
    return verdict;
  }
};

/// What RouteNode needs of the ECU, scripted.
struct FakeApp {
  struct Meas {
    double x_m{0}, y_m{0}, psi_rad{0};
  };
  struct Diag {
    bool pose_fresh{true};
  };
  ecu::SupervisorState st{ecu::SupervisorState::Ready};
  Meas meas{};
  Diag diag{};
  std::int64_t t0{0};
  Status load_result{Status::Ok}, join_result{Status::Ok};
  const Traj* loaded{nullptr};
  int loads{0}, joins{0};
  ecu::SupervisorState state() const { return st; }
  const Meas& measurement() const { return meas; }
  const Diag& diagnostics() const { return diag; }
  std::int64_t trajectory_t0_us() const { return t0; }
  Status load_trajectory(const Traj& r, std::int64_t) {
    ++loads;
    if (load_result == Status::Ok) loaded = &r;
    return load_result;
  }
  Status join_trajectory(const Traj& r, std::int64_t t0_us, std::int64_t) {
    ++joins;
    if (join_result == Status::Ok) {
      loaded = &r;
      t0 = t0_us;
    }
    return join_result;
  }
};

using Node = ecu::RouteNode<double, Traj, FakeAuth, MemStore, 300>;

inline std::vector<std::uint8_t> encode(const route::RouteRaw& r, std::uint32_t fv) {
  std::vector<std::uint8_t> m(route::message_size(r.n_waypoints));
  (void)route::detail::write_message(r, r.waypoints.data(), r.n_waypoints, fv, m.data(), m.size());
  return m;
}

/// Starts `sender` on ROUTE_REQUEST (flow control on its FC id) with message m at t_us.
inline void start_route_sender(isotp::Sender<512>& sender, const std::vector<std::uint8_t>& m, std::int64_t t_us) {
  isotp::TxConfig tc;
  tc.tx_id = ecu::kRouteRequestId;
  tc.fc_id = ecu::kRouteFlowControlId;
  CHECK(sender.configure(tc) == Status::Ok);
  CHECK(sender.start(m.data(), m.size(), t_us) == Status::Ok);
}

/// The node, its fakes, one step boundary + transmit per call.
struct Rig {
  FakeAuth auth;
  MemStore store;
  FakeApp app;
  std::unique_ptr<Node> node = std::make_unique<Node>();
  std::int64_t t{0};
  std::vector<can::Frame> out;
  explicit Rig(const ecu::RouteNodeConfig<double>& c = ecu::RouteNodeConfig<double>{}) {
    CHECK(node->configure(c, auth, store) == Status::Ok);
    node->adopt(nullptr);
  }
  /// One period: boundary, (submission by the caller before), end, transmit, plan.
  void period(bool plan = true) {
    t += 10000;
    node->begin_step(app, t);
    node->end_step(app, t);
    can::Frame tx[Node::kMaxTxPerStep];
    const std::size_t n = node->transmit(t, tx, Node::kMaxTxPerStep);
    for (std::size_t i = 0; i < n; ++i) out.push_back(tx[i]);
    if (plan) (void)node->plan_pending();
  }
  void send(const std::vector<std::uint8_t>& m) { node->submit(m.data(), m.size(), t); }
  /// The result of the last answer.
  route::RouteResult last_answer() const { return node->last_result(); }
};

}  // namespace route_rig
