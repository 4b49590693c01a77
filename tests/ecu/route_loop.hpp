// The route tests' closed loop: the host ECU (ecu::HostEcuApp<double> over the product
// controller) with its route channel (ecu::RouteNode, the real AES-128-CMAC of mbedTLS and an
// in-memory freshness store), the vehicle as a CAN node (vehicle::VehicleNode) and the
// kinematic bicycle (loop::BicyclePlant), all over in-memory frames; routes are uploaded frame
// by frame with the core ISO-TP sender on ROUTE_REQUEST, the ECU answers flow control and
// ROUTE_STATUS. plan_pending() runs after every step (the idle time of one thread).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "ztrack/app/control_types.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/ecu/ecu_app_instances.hpp"
#include "ztrack/ecu/route_node.hpp"
#include "ztrack/isotp/isotp_tx.hpp"
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack/platform/linux/mbedtls_cmac_authenticator.hpp"
#include "ztrack/route/route_codec.hpp"
#include "ztrack/vehicle/vehicle_node.hpp"

namespace route_loop {

using namespace ztrack;
using Traj = app::HostTrajectory<double>;
using Ctl = app::HostTrackingController<double>;
using Ecu = ecu::HostEcuApp<double>;

/// Freshness store in memory; fail_load / fail_store simulate an unreadable / unwritable record.
struct MemStore {
  std::uint64_t value{0};
  bool provisioned{true};
  bool fail_store{false};
  std::uint32_t stores{0};
  Status load(std::uint64_t& v) const {
    if (!provisioned) return Status::NotReady;
    v = value;
    return Status::Ok;
  }
  Status store(std::uint64_t v) {
    if (fail_store) return Status::CorruptInput;
    if (v < value) return Status::InvalidArgument;
    value = v;
    ++stores;
    return Status::Ok;
  }
};

using Node = ecu::RouteNode<double, Traj, platform::MbedTlsCmacAuthenticator, MemStore>;

/// The test key (RFC 4493's example key).
inline const std::uint8_t kKey[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                      0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};

/// A constant-speed route through (x m, y m, heading rad) waypoints at speed_m_s.
inline route::RouteRaw make_route(std::uint16_t id, const std::vector<Pose2<double>>& wps, double speed_m_s = 5.0,
                                  double kappa = 0.2, double sigma = 0.05) {
  route::RouteRaw r{};
  r.route_id = id;
  r.kappa_max_1e6_per_m = static_cast<std::uint32_t>(kappa * 1e6 + 0.5);
  r.sigma_max_1e6_per_m2 = static_cast<std::uint32_t>(sigma * 1e6 + 0.5);
  r.speed_mm_s = static_cast<std::uint16_t>(speed_m_s * 1e3 + 0.5);
  r.n_waypoints = static_cast<std::uint8_t>(wps.size());
  for (std::size_t i = 0; i < wps.size() && i < route::kMaxWaypoints; ++i) {
    r.waypoints[i].x_mm = static_cast<std::int32_t>(std::lround(wps[i].x_m * 1e3));
    r.waypoints[i].y_mm = static_cast<std::int32_t>(std::lround(wps[i].y_m * 1e3));
    r.waypoints[i].heading_1e4_rad = static_cast<std::int16_t>(std::lround(wps[i].psi_rad * 1e4));
  }
  return r;
}

/// The ECU, its route channel, the vehicle node and the plant, stepped together every 10 ms.
struct Loop {
  static constexpr std::int64_t kT = 10000;
  platform::MbedTlsCmacAuthenticator auth;
  MemStore store;
  std::unique_ptr<Ctl> ctl = std::make_unique<Ctl>();
  std::unique_ptr<Ecu> ecu = std::make_unique<Ecu>(*ctl);
  std::unique_ptr<Node> node = std::make_unique<Node>();
  std::unique_ptr<Traj> start_up;  ///< the configuration's route (optional)
  vehicle::VehicleNode<double> veh;
  loop::BicyclePlant<double> plant;
  isotp::Sender<1024> sender;
  route::SecOcParams secoc{0, 0x6A0};
  std::uint32_t freshness{0};  ///< the planner's counter
  std::int64_t t_us{0};
  bool engage{false};
  bool auto_engage{true};      ///< ENGAGE once the ECU reports READY (a driver's edge)
  bool plan_each_step{true};   ///< plan_pending() after every step
  bool drop_next_cf{false};    ///< drop the next consecutive frame of the upload (sequence error)
  bool stall_upload{false};    ///< the sender goes silent after its first frame
  std::vector<can::Frame> route_status;   ///< every ROUTE_STATUS received
  std::vector<can::Frame> answers;        ///< the ROUTE_STATUS frames that answer a message
  std::vector<can::Frame> commands;       ///< every STEERING_CMD / ACCEL_CMD the ECU sent
  double max_error_m{0};                  ///< max tracking error while TRACKING
  bool use_node{true};                    ///< false: the ECU alone (no route channel frames)
  bool hold_until_tracking{false};        ///< the plant stands still until the ECU first tracks
  bool tracked{false};                    ///< the ECU has been TRACKING

  explicit Loop(const std::vector<Pose2<double>>* start_route = nullptr, std::int64_t tracking_us = 0) {
    app::ControllerParams<double> p;
    p.period_us = kT;
    (void)ctl->configure(p);
    (void)ecu->configure(ecu::EcuConfig<double>{});
    (void)auth.set_key(0, kKey);
    ecu::RouteNodeConfig<double> nc;
    (void)node->configure(nc, auth, store);
    if (start_route != nullptr) {
      start_up = std::make_unique<Traj>();
      planner::CcPlanner<double> pl;
      (void)pl.configure({0.2, 0.05});
      auto path = std::make_unique<planner::CcPath<double, Traj::capacity>>();
      (void)pl.plan_waypoints(start_route->data(), start_route->size(), *path);
      (void)start_up->build(*path, 5.0);
      (void)ecu->load_trajectory(*start_up, tracking_us);
    }
    node->adopt(start_up.get());
    (void)veh.configure(vehicle::VehicleNodeConfig<double>{});
    (void)plant.configure(loop::BicyclePlantParams<double>{});
    isotp::TxConfig tc;
    tc.tx_id = 0x6A0;
    tc.fc_id = 0x6A8;
    (void)sender.configure(tc);
  }

  /// Places the vehicle (at rest unless v given).
  void place(double x, double y, double psi, double v = 0.0, double steer = 0.0) {
    loop::BicyclePlantState<double> s;
    s.x_m = x;
    s.y_m = y;
    s.psi_rad = psi;
    s.v_m_s = v;
    s.steer_rad = steer;
    plant.reset(s);
  }

  /// Seals and starts uploading an encoded message (freshness already in it).
  void upload_bytes(const std::uint8_t* msg, std::size_t n) { (void)sender.start(msg, n, t_us); }

  /// Encodes route r with the next freshness (or `fv`), seals it and starts the upload.
  std::vector<std::uint8_t> message(const route::RouteRaw& r, std::uint32_t fv) {
    std::vector<std::uint8_t> buf(route::kMaxDescribableBytes);
    const std::size_t n = route::detail::write_message(r, r.waypoints.data(), r.n_waypoints, fv, buf.data(), buf.size());
    buf.resize(n);
    (void)route::seal_route(buf.data(), n, auth, secoc);
    return buf;
  }
  void upload(const route::RouteRaw& r) {
    const std::vector<std::uint8_t> m = message(r, ++freshness);
    upload_bytes(m.data(), m.size());
  }

  /// One period: the ECU's route channel boundary, the vehicle's frames and the upload's into
  /// the ECU, its step, the answers back to the vehicle and the sender, the plant advanced.
  void period() {
    t_us += kT;
    std::vector<can::Frame> to_ecu;
    {
      const loop::BicyclePlantState<double>& s = plant.state();
      vehicle::PublishRequest req;
      req.engage = engage ? can::gen::EngageReqValue::kEngage : can::gen::EngageReqValue::kNone;
      can::Frame f[vehicle::VehicleNode<double>::kMaxTxPerPublication];
      const std::size_t n = veh.publish({s.x_m, s.y_m, s.psi_rad, s.v_m_s, s.steer_rad}, req, f,
                                        vehicle::VehicleNode<double>::kMaxTxPerPublication);
      for (std::size_t i = 0; i < n; ++i) to_ecu.push_back(f[i]);
    }
    if (use_node) node->begin_step(*ecu, t_us);
    // The upload: every frame due in this period (STmin 0: all of a block at once).
    can::Frame uf;
    sender.poll(t_us);
    while (sender.next_frame(t_us, uf)) {
      const bool cf = (uf.data[0] >> 4) == 2;
      if (cf && drop_next_cf) {
        drop_next_cf = false;
        continue;
      }
      if (use_node) (void)node->on_frame(uf, t_us);
      if (stall_upload) {
        sender.abort();
        break;
      }
    }
    if (use_node) node->poll(t_us);
    can::Frame tx[Ecu::kMaxTxPerStep + Node::kMaxTxPerStep];
    std::size_t n_tx = ecu->step(t_us, to_ecu.data(), to_ecu.size(), tx, Ecu::kMaxTxPerStep);
    for (std::size_t i = 0; i < n_tx; ++i) {
      if (tx[i].id == can::gen::SteeringCmd<double>::kMsg.id || tx[i].id == can::gen::AccelCmd<double>::kMsg.id) {
        commands.push_back(tx[i]);
      }
    }
    if (use_node) {
      node->end_step(*ecu, t_us);
      const std::uint32_t a0 = node->statistics().answers;
      const std::size_t n_node = node->transmit(t_us, tx + n_tx, Node::kMaxTxPerStep);
      std::uint32_t n_answers = node->statistics().answers - a0;
      for (std::size_t i = n_tx; i < n_tx + n_node && n_answers > 0; ++i) {
        if (tx[i].id == can::gen::RouteStatus<double>::kMsg.id) {
          answers.push_back(tx[i]);
          --n_answers;
        }
      }
      n_tx += n_node;
    }
    for (std::size_t i = 0; i < n_tx; ++i) {
      if (tx[i].id == 0x6A8) (void)sender.on_frame(tx[i], t_us);
      if (tx[i].id == can::gen::RouteStatus<double>::kMsg.id) route_status.push_back(tx[i]);
      (void)veh.receive(tx[i], t_us);
    }
    if (ecu->state() == ecu::SupervisorState::Tracking) {
      max_error_m = std::fmax(max_error_m, ecu->diagnostics().tracking_error_m);
    }
    const int st = veh.received().status.state;
    if (auto_engage && st == static_cast<int>(can::gen::SupervisorStateValue::kReady)) engage = true;
    if (st != static_cast<int>(can::gen::SupervisorStateValue::kReady) &&
        st != static_cast<int>(can::gen::SupervisorStateValue::kTracking)) {
      engage = false;
    }
    const vehicle::VehicleCommand<double> c = veh.command(t_us, plant.state().v_m_s);
    app::ActuatorCommand<double> cmd;
    cmd.steer_rad = c.steer_rad;
    cmd.steer_rate_rad_s = c.steer_rate_rad_s;
    cmd.accel_m_s2 = c.accel_m_s2;
    cmd.gear = c.gear;
    tracked = tracked || ecu->state() == ecu::SupervisorState::Tracking;
    if (!hold_until_tracking || tracked) (void)plant.advance(cmd, 1e-6 * static_cast<double>(kT));
    if (use_node && plan_each_step) (void)node->plan_pending();
  }

  void run(int periods) {
    for (int i = 0; i < periods; ++i) period();
  }

  /// The last ROUTE_STATUS decoded: result, route id, active id, progress raw.
  struct StatusValues {
    int result{-1}, route_id{-1}, active_id{-1}, progress{-1};
  };
  static StatusValues decode_status(const can::Frame& f) {
    using Rs = can::gen::RouteStatus<double>;
    StatusValues v;
    v.result = static_cast<int>(can::decode_raw(Rs::kRouteResult, f.data).value);
    v.route_id = static_cast<int>(can::decode_raw(Rs::kRouteId, f.data).value);
    v.active_id = static_cast<int>(can::decode_raw(Rs::kActiveRouteId, f.data).value);
    v.progress = static_cast<int>(can::decode_raw(Rs::kRouteProgress, f.data).value);
    return v;
  }
  StatusValues last_status() const {
    return route_status.empty() ? StatusValues{} : decode_status(route_status.back());
  }
};

}  // namespace route_loop
