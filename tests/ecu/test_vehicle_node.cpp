// Pins the core vehicle node (core/include/ztrack/vehicle/vehicle_node.hpp): its frames
// (counters, CRCs, one epoch per pose, ENGAGE_REQUEST every n-th publication) decode as
// the ECU's receive table expects, and the ECU's commands become the effective command:
// applied while fresh and active, coasting while inactive, fallback braking when stale,
// the standstill hold, and frames that fail their checks never used.
#include "CppUTest/TestHarness.h"

#include <cstdint>

#include "ztrack/can/messages.hpp"
#include "ztrack/ecu/command_encoder.hpp"
#include "ztrack/ecu/ecu_inputs.hpp"
#include "ztrack/vehicle/vehicle_node.hpp"

namespace zc = ztrack::can;
namespace g = ztrack::can::gen;
namespace zv = ztrack::vehicle;
using ztrack::Status;

namespace {
constexpr std::int64_t kT = 10000;

struct Pair {
  zv::VehicleNode<double> veh;
  ztrack::ecu::CommandEncoder<double> ecu;  // the ECU's frames, as EcuApp encodes them
  Pair() { CHECK(veh.configure(zv::VehicleNodeConfig<double>{}) == Status::Ok); }
  void send_commands(std::int64_t t_us, double rate, double accel, bool active, bool standstill = false) {
    ztrack::ecu::LimitedCommand<double> c;
    c.steer_rad = 0.1;
    c.steer_rate_rad_s = rate;
    c.accel_m_s2 = accel;
    veh.receive(ecu.steering(c, active), t_us);
    veh.receive(ecu.accel(c, active, standstill), t_us);
  }
};
}  // namespace

TEST_GROUP(VehicleNode){};

TEST(VehicleNode, RejectsBadConfiguration) {
  zv::VehicleNode<double> v;
  zv::VehicleNodeConfig<double> c;
  c.cmd_timeout_us = 0;
  CHECK(v.configure(c) == Status::InvalidArgument);
  c = zv::VehicleNodeConfig<double>{};
  c.fallback_brake_m_s2 = -1.0;
  CHECK(v.configure(c) == Status::InvalidArgument);
  c = zv::VehicleNodeConfig<double>{};
  c.engage_every_n = 0;
  CHECK(v.configure(c) == Status::InvalidArgument);
}

TEST(VehicleNode, PublicationsDecodeThroughTheEcuReceiveTable) {
  zv::VehicleNode<double> v;
  CHECK(v.configure(zv::VehicleNodeConfig<double>{}) == Status::Ok);
  ztrack::ecu::EcuRxTable<double> rx;
  rx.configure(3, 2);
  const zv::SensedState<double> s{12.345, -6.5, 3.5, 4.25, -0.125};  // heading beyond pi: wrapped
  zv::PublishRequest req;
  req.engage = g::EngageReqValue::kEngage;
  for (int i = 0; i < 20; ++i) {
    zc::Frame f[zv::VehicleNode<double>::kMaxTxPerPublication];
    const std::size_t n = v.publish(s, req, f, 4);
    LONGS_EQUAL(i % 2 == 0 ? 4 : 3, n);  // ENGAGE_REQUEST every second publication
    for (std::size_t k = 0; k < n; ++k) {
      CHECK_TRUE(zc::crc_ok(f[k]));
      CHECK(rx.consume(f[k], i * kT) != ztrack::ecu::EcuRxTable<double>::kNone);
    }
    LONGS_EQUAL(rx.values().pose_xy.epoch, rx.values().pose_heading.epoch);
    LONGS_EQUAL(i % 16, rx.values().pose_xy.epoch);
  }
  LONGS_EQUAL(0, rx.counters().rejected);
  DOUBLES_EQUAL(12.345, rx.values().pose_xy.x_m, 1e-9);
  DOUBLES_EQUAL(-6.5, rx.values().pose_xy.y_m, 1e-9);
  DOUBLES_EQUAL(3.5 - 2.0 * 3.14159265358979, rx.values().pose_heading.psi_rad, 1e-4);
  CHECK_TRUE(rx.values().pose_heading.valid);
  DOUBLES_EQUAL(4.25, rx.values().vehicle.v_m_s, 1e-9);
  DOUBLES_EQUAL(-0.125, rx.values().vehicle.steer_rad, 1e-9);
  CHECK(rx.values().engage == ztrack::ecu::EngageRequest::Engage);
  LONGS_EQUAL(20, v.publications());
}

TEST(VehicleNode, StoppedStreamsAndSmallBuffers) {
  zv::VehicleNode<double> v;
  CHECK(v.configure(zv::VehicleNodeConfig<double>{}) == Status::Ok);
  zv::PublishRequest req;
  req.pose = false;
  req.vehicle_state = false;
  zc::Frame f[4];
  LONGS_EQUAL(1, v.publish(zv::SensedState<double>{}, req, f, 4));  // ENGAGE_REQUEST only
  CHECK_EQUAL(g::EngageRequest<double>::kMsg.id, f[0].id);
  LONGS_EQUAL(0, v.publish(zv::SensedState<double>{}, req, f, 4));
  req = zv::PublishRequest{};
  LONGS_EQUAL(2, v.publish(zv::SensedState<double>{}, req, f, 2));
  LONGS_EQUAL(2, v.tx_dropped());
}

TEST(VehicleNode, FreshActiveCommandIsApplied) {
  Pair p;
  p.send_commands(0, 0.3, -1.25, true);
  const auto c = p.veh.command(5000, 3.0);
  CHECK_TRUE(c.steer_active);
  DOUBLES_EQUAL(0.1, c.steer_rad, 1e-9);
  DOUBLES_EQUAL(0.3, c.steer_rate_rad_s, 1e-9);
  DOUBLES_EQUAL(-1.25, c.accel_m_s2, 1e-9);
  CHECK_FALSE(c.fallback_braking);
}

TEST(VehicleNode, InactiveCommandCoastsAndStaleCommandBrakes) {
  Pair p;
  p.send_commands(0, 0.3, 1.0, false);
  auto c = p.veh.command(10000, 3.0);
  CHECK_FALSE(c.steer_active);
  DOUBLES_EQUAL(0.0, c.steer_rate_rad_s, 0);
  DOUBLES_EQUAL(0.0, c.accel_m_s2, 0);
  CHECK_FALSE(c.fallback_braking);
  // Older than the 50 ms command timeout: the vehicle brakes by itself.
  c = p.veh.command(50000, 3.0);
  CHECK_FALSE(c.fallback_braking);
  c = p.veh.command(50001, 3.0);
  CHECK_TRUE(c.fallback_braking);
  DOUBLES_EQUAL(-2.0, c.accel_m_s2, 0);
  // Before any command at all: fallback braking too.
  zv::VehicleNode<double> fresh;
  CHECK(fresh.configure(zv::VehicleNodeConfig<double>{}) == Status::Ok);
  CHECK_TRUE(fresh.command(0, 0.0).fallback_braking);
}

TEST(VehicleNode, StandstillRequestHoldsTheBrakeAtStandstill) {
  Pair p;
  p.send_commands(0, 0.0, -0.5, true, true);
  DOUBLES_EQUAL(-0.5, p.veh.command(0, 1.0).accel_m_s2, 1e-9);  // still moving: the request
  DOUBLES_EQUAL(-2.0, p.veh.command(0, 0.04).accel_m_s2, 1e-9); // stopped: hold
}

TEST(VehicleNode, FramesFailingTheirChecksAreNotUsed) {
  Pair p;
  p.send_commands(0, 0.3, 1.0, true);
  ztrack::ecu::LimitedCommand<double> c;
  c.accel_m_s2 = -3.0;
  zc::Frame bad = p.ecu.accel(c, true, false);
  bad.data[5] = static_cast<std::uint8_t>(bad.data[5] ^ 0x01);
  CHECK(p.veh.receive(bad, 10000) == ztrack::can::RxTable<zv::VehicleRxSpec<double>>::kNone);
  DOUBLES_EQUAL(1.0, p.veh.command(10000, 3.0).accel_m_s2, 1e-9);
  LONGS_EQUAL(1, p.veh.rx_crc_errors());
  LONGS_EQUAL(1, p.veh.rx_counters().rejected);
}

TEST(VehicleNode, ControllerStatusIsDecoded) {
  Pair p;
  LONGS_EQUAL(-1, p.veh.received().status.state);
  ztrack::ecu::StatusReport<double> r;
  r.state = ztrack::ecu::SupervisorState::SafeStop;
  r.reason = ztrack::ecu::Reason::PoseTimeout;
  LONGS_EQUAL(zv::kRxControllerStatus, p.veh.receive(p.ecu.status(r), 0));
  LONGS_EQUAL(3, p.veh.received().status.state);
  LONGS_EQUAL(2, p.veh.received().status.fault);
}

TEST(VehicleNode, GearRequestAndBrakingAgainstTheMotion) {
  // GEAR_REQ decodes to the gear to engage; a raw value outside [0, 1] refuses the frame.
  Pair p;
  ztrack::ecu::LimitedCommand<double> c;
  c.accel_m_s2 = -0.4;
  c.gear = -1;
  CHECK(p.veh.receive(p.ecu.accel(c, true, false), 0) == zv::kRxAccelCmd);
  auto v = p.veh.command(0, 0.0);
  CHECK_EQUAL(-1, int(v.gear));
  DOUBLES_EQUAL(-0.4, v.accel_m_s2, 1e-9);
  zc::Frame bad = p.ecu.accel(c, true, false);
  zc::put_raw(g::AccelCmd<double>::kGearReq, 3, bad.data);
  zc::seal(bad, zc::alive_counter(bad));
  CHECK(p.veh.receive(bad, 10000) == ztrack::can::RxTable<zv::VehicleRxSpec<double>>::kNone);
  // The standstill hold and the fallback brake a reversing vehicle with a > 0.
  Pair q;
  q.send_commands(0, 0.0, -0.5, true, true);
  DOUBLES_EQUAL(2.0, q.veh.command(0, -0.04).accel_m_s2, 1e-9);
  const auto s = q.veh.command(60000, -1.0);
  CHECK_TRUE(s.fallback_braking);
  DOUBLES_EQUAL(2.0, s.accel_m_s2, 0);
  CHECK_EQUAL(-1, int(s.gear));  // no request: the gear of the motion
}
