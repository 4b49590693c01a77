// The ECU application over the loopback CAN bus with a fake controller and a fake
// vehicle/localisation node: engage -> TRACKING -> commands flow; stale vehicle state
// -> SAFE_STOP within 3 periods of the timeout, visible in the status frames; a
// bad-CRC frame is ignored; NaN from the controller never reaches a frame.
#include "CppUTest/TestHarness.h"

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <limits>

#include "ecu_period.hpp"
#include "scalar_testing.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/hal/loopback_bus.hpp"

namespace zc = ztrack::can;
namespace g = ztrack::can::gen;
using ztrack::Status;
using namespace ztrack::ecu;

namespace {

constexpr std::int64_t kT = 10000;  // control period, 10 ms

struct Ref {};  // the fake controller ignores the reference

template <class S>
struct Meas {
  S x_m{}, y_m{}, psi_rad{}, v_m_s{}, steer_rad{};
};

template <class S>
struct FakeOut {
  struct {
    S steer_rad{}, steer_rate_rad_s{}, accel_m_s2{};
    std::int8_t gear{1};
  } cmd;
  Status status{Status::Ok};
  struct {
    S error_m{};
    bool goal_reached{false};
  } diag;
};

/// Commands a fixed steering angle/rate and acceleration; injectable faults.
template <class S>
struct FakeController {
  S steer{S(0.1)}, rate{S(0.2)}, accel{S(1.0)}, error{S(0.05)};
  std::int8_t gear{1};  // gear asked for (+1 forward, -1 reverse)
  bool goal{false};  // report the goal reached (a profiled route's stop)
  Status status{Status::Ok};
  Status start_status{Status::Ok};
  int starts{0};
  int steps{0};
  std::int64_t t0{-1};
  Meas<S> last{};
  Status start(const Ref&, std::int64_t t0_us) {
    ++starts;
    t0 = t0_us;
    return start_status;
  }
  FakeOut<S> step(std::int64_t, const Meas<S>& m) {
    ++steps;
    last = m;
    FakeOut<S> o;
    o.cmd.steer_rad = steer;
    o.cmd.steer_rate_rad_s = rate;
    o.cmd.accel_m_s2 = accel;
    o.cmd.gear = gear;
    o.status = status;
    o.diag.error_m = error;
    o.diag.goal_reached = goal;
    return o;
  }
};

/// Status frame contents as seen by the vehicle.
struct StatusSeen {
  int state{-1};
  int reason{-1};
  bool pose_ok{false}, vs_ok{false}, en_ok{false};
  double tracking_error_m{0};
};

/// Vehicle + localisation node on the other end of the bus: integrates the commands
/// (unicycle with speed/steer from the frames), sends state, pose and engage frames,
/// and checks every frame the ECU sends.
template <class S>
struct FakeVehicle {
  explicit FakeVehicle(ztrack::hal::CanBus& bus) : bus_(bus) {}
  bool send_vehicle_state{true};
  bool send_pose{true};
  bool corrupt_next_vehicle_state{false};
  bool steer_out_of_range{false};  // CRC-valid VEHICLE_STATE with STEER_ANGLE beyond its DBC range
  bool mismatch_epochs{false};
  g::EngageReqValue engage{g::EngageReqValue::kNone};
  double v{0}, steer{0}, x{0}, y{0}, psi{0};
  double x_offset{0}, psi_offset{0};  // added to the sent pose only (a localisation jump)
  double pos_noise_m{0}, psi_noise_rad{0};  // uniform noise amplitude on the sent pose (seeded)
  std::uint32_t noise_state{12345u};
  double noise() {  // uniform in [-1, 1), deterministic (LCG)
    noise_state = noise_state * 1664525u + 1013904223u;
    return static_cast<double>(noise_state >> 8) / 8388608.0 - 1.0;
  }
  std::uint8_t c_vs{0}, c_xy{0}, c_hd{0}, c_en{0}, epoch{0};
  StatusSeen status{};
  int frames_seen{0};
  int bad_frames{0};       // CRC/counter/range/finiteness violations in ECU frames
  int n_status{0};
  bool steer_active{false}, accel_active{false}, standstill_req{false};
  double steer_cmd{0}, rate_cmd{0}, accel_cmd{0};
  int gear_cmd{-1};      // GEAR_REQ raw (0 FORWARD, 1 REVERSE)
  bool hold_v{false};    // keep v as set by the test (a vehicle rolling regardless of the commands)
  int last_ctr[3] = {-1, -1, -1};

  void send_inputs(std::int64_t t_us) {
    using VS = g::VehicleState<double>;
    using PX = g::PoseXy<double>;
    using PH = g::PoseHeading<double>;
    using EN = g::EngageRequest<double>;
    if (send_vehicle_state) {
      zc::Frame f = zc::blank_frame(VS::kMsg);
      zc::encode(VS::kVehicleSpeed, v, f.data);
      zc::encode(VS::kSteerAngle, steer, f.data);
      if (steer_out_of_range) zc::put_raw(VS::kSteerAngle, 200000, f.data);  // 2 rad > 1 rad max
      zc::seal(f, c_vs);
      c_vs = zc::next_counter(c_vs);
      if (corrupt_next_vehicle_state) {
        zc::encode(VS::kVehicleSpeed, 55.0, f.data);  // payload changed after sealing
        corrupt_next_vehicle_state = false;
      }
      bus_.send(f);
    }
    if (send_pose) {
      zc::Frame f = zc::blank_frame(PX::kMsg);
      zc::encode_raw(PX::kPoseEpoch, epoch, f.data);
      zc::encode(PX::kPoseX, x + x_offset + pos_noise_m * noise(), f.data);
      zc::encode(PX::kPoseY, y + pos_noise_m * noise(), f.data);
      zc::seal(f, c_xy);
      c_xy = zc::next_counter(c_xy);
      bus_.send(f);
      zc::Frame h = zc::blank_frame(PH::kMsg);
      zc::encode_raw(PH::kPoseEpoch, mismatch_epochs ? (epoch + 1) % 16 : epoch, h.data);
      zc::encode(PH::kPoseHeading, std::remainder(psi + psi_offset + psi_noise_rad * noise(), 2.0 * M_PI), h.data);
      zc::encode_raw(PH::kPoseValid, 1, h.data);
      zc::seal(h, c_hd);
      c_hd = zc::next_counter(c_hd);
      bus_.send(h);
      epoch = static_cast<std::uint8_t>((epoch + 1) % 16);
    }
    if (t_us % (2 * kT) == 0) {
      zc::Frame f = zc::blank_frame(EN::kMsg);
      zc::encode_raw(EN::kEngageReq, static_cast<std::int64_t>(engage), f.data);
      zc::seal(f, c_en);
      c_en = zc::next_counter(c_en);
      bus_.send(f);
    }
  }

  void check_counter(int idx, const zc::Frame& f) {
    const int c = zc::alive_counter(f);
    if (last_ctr[idx] >= 0 && c != (last_ctr[idx] + 1) % 16) ++bad_frames;
    last_ctr[idx] = c;
  }

  template <class Spec>
  double phys(const Spec& s, const zc::Frame& f) {
    const auto r = zc::decode(s, f.data);
    if (!r.ok() || !std::isfinite(r.value)) ++bad_frames;
    return r.value;
  }

  void receive() {
    using ST = g::SteeringCmd<double>;
    using AC = g::AccelCmd<double>;
    using CS = g::ControllerStatus<double>;
    zc::Frame f{};
    while (bus_.poll(f)) {
      ++frames_seen;
      if (!zc::crc_ok(f) || f.len != 8) ++bad_frames;
      if (f.id == ST::kMsg.id) {
        check_counter(0, f);
        steer_active = zc::decode_raw(ST::kSteerReqActive, f.data).value == 1;
        steer_cmd = phys(ST::kSteerAngleCmd, f);
        rate_cmd = phys(ST::kSteerRateCmd, f);
      } else if (f.id == AC::kMsg.id) {
        check_counter(1, f);
        accel_active = zc::decode_raw(AC::kAccelReqActive, f.data).value == 1;
        standstill_req = zc::decode_raw(AC::kStandstillReq, f.data).value == 1;
        const auto gr = zc::decode_raw(AC::kGearReq, f.data);
        if (!gr.ok()) ++bad_frames;
        gear_cmd = static_cast<int>(gr.value);
        accel_cmd = phys(AC::kAccelReq, f);
      } else if (f.id == CS::kMsg.id) {
        check_counter(2, f);
        ++n_status;
        status.state = static_cast<int>(zc::decode_raw(CS::kSupervisorState, f.data).value);
        status.reason = static_cast<int>(zc::decode_raw(CS::kFaultCode, f.data).value);
        status.pose_ok = zc::decode_raw(CS::kPoseOk, f.data).value == 1;
        status.vs_ok = zc::decode_raw(CS::kVehicleStateOk, f.data).value == 1;
        status.en_ok = zc::decode_raw(CS::kEngageRequestOk, f.data).value == 1;
        status.tracking_error_m = phys(CS::kTrackingError, f);
      } else {
        ++bad_frames;
      }
    }
  }

  /// Plant: the steering follows the command, speed integrates the accel (no reversing).
  void move(double dt) {
    if (accel_active && !hold_v) v = std::max(0.0, v + accel_cmd * dt);
    if (steer_active) steer = steer_cmd;
    x += v * std::cos(psi) * dt;
    y += v * std::sin(psi) * dt;
    psi += v * std::tan(steer) / 2.5 * dt;
  }

  ztrack::hal::CanBus& bus_;
};

template <class S>
struct Rig {
  ztrack::hal::LoopbackLink<64> link;
  FakeController<S> ctl;
  EcuApp<S, FakeController<S>, Ref, Meas<S>> app{ctl};
  FakeVehicle<S> veh{link.b()};
  Ref ref;
  std::int64_t t{0};
  std::size_t tx_capacity{8};
  std::size_t last_n_tx{0};

  explicit Rig(bool configure = true) {
    if (configure) {
      EcuConfig<S> cfg;
      CHECK(app.configure(cfg) == Status::Ok);
      CHECK(app.load_trajectory(ref, 0) == Status::Ok);
    }
  }
  /// One period: vehicle sends, ECU steps on what it received, vehicle reads and moves.
  void period() {
    t += kT;
    veh.send_inputs(t);
    last_n_tx = ztrack_test::ecu_period<64, 8>(app, link, t, tx_capacity);
    veh.receive();
    veh.move(1e-6 * static_cast<double>(kT));
  }
  void run(int n) {
    for (int i = 0; i < n; ++i) period();
  }
  /// One period whose POSE_XY/POSE_HEADING frames carry a receive timestamp lag_us before the step.
  void period_with_pose_stamp_lag(std::int64_t lag_us) {
    t += kT;
    veh.send_inputs(t);
    zc::Frame rx[64];
    std::size_t n = 0;
    while (n < 64 && link.a().poll(rx[n])) {
      if (rx[n].id == g::PoseXy<double>::kMsg.id || rx[n].id == g::PoseHeading<double>::kMsg.id) {
        rx[n].timestamp_us = t - lag_us;
      }
      ++n;
    }
    zc::Frame tx[8];
    last_n_tx = app.step(t, rx, n, tx, tx_capacity);
    for (std::size_t k = 0; k < last_n_tx; ++k) link.a().send(tx[k]);
    veh.receive();
    veh.move(1e-6 * static_cast<double>(kT));
  }
  void engage() {
    run(10);
    CHECK(app.state() == SupervisorState::Ready);
    veh.engage = g::EngageReqValue::kEngage;
    run(3);
    CHECK(app.state() == SupervisorState::Tracking);
  }
};

}  // namespace

TEST_GROUP(EcuApp){};

template <class S>
static void engage_and_commands_flow(double tol) {
  Rig<S> r;
  r.run(10);
  CHECK(r.app.state() == SupervisorState::Ready);
  CHECK_EQUAL(1, r.veh.status.state);  // READY visible on the bus
  CHECK_FALSE(r.veh.steer_active);
  CHECK_FALSE(r.veh.accel_active);
  CHECK_EQUAL(0, r.ctl.steps);  // no controller step before TRACKING
  r.veh.engage = g::EngageReqValue::kEngage;
  r.run(3);
  CHECK(r.app.state() == SupervisorState::Tracking);
  CHECK_EQUAL(1, r.ctl.starts);
  CHECK_EQUAL(2, r.veh.status.state);
  // Commands flow, limited: steering slews at 1 rad/s (0.01 rad per period) to 0.1 rad,
  // rate 0.2 rad/s passes, accel ramps at 10 m/s^3 (0.1 per period) to 1 m/s^2.
  const int before = r.ctl.steps;
  r.run(20);
  CHECK_EQUAL(before + 20, r.ctl.steps);
  CHECK_TRUE(r.veh.steer_active);
  CHECK_TRUE(r.veh.accel_active);
  DOUBLES_EQUAL(0.1, r.veh.steer_cmd, 0.5e-5 + tol);
  DOUBLES_EQUAL(0.2, r.veh.rate_cmd, 0.5e-4 + tol);
  DOUBLES_EQUAL(1.0, r.veh.accel_cmd, 0.5e-3 + tol);
  DOUBLES_EQUAL(0.05, r.veh.status.tracking_error_m, 0.5e-3 + tol);
  CHECK_TRUE(r.veh.status.pose_ok && r.veh.status.vs_ok && r.veh.status.en_ok);
  CHECK(r.veh.v > 0.1);
  // The controller saw the measurement the vehicle sent (1 mm / 1e-4 rad quantisation).
  DOUBLES_EQUAL(r.veh.v, ztrack_test::to_double(r.ctl.last.v_m_s), 0.02);
  DOUBLES_EQUAL(0.1, ztrack_test::to_double(r.ctl.last.steer_rad), 0.5e-5 + tol);
  CHECK(std::fabs(ztrack_test::to_double(r.ctl.last.x_m) - r.veh.x) < 0.05);
  CHECK_EQUAL(0, r.veh.bad_frames);
  CHECK_EQUAL(3U, r.last_n_tx);
  CHECK_EQUAL(0U, r.app.diagnostics().rx_rejected);
}

TEST(EcuApp, EngageTrackingCommandsFlowDouble) { engage_and_commands_flow<double>(1e-9); }
TEST(EcuApp, EngageTrackingCommandsFlowFloat) { engage_and_commands_flow<float>(2e-6); }
// Fixed: the codec decodes a 1/n factor exactly rounded (0.5 ulp) and the commands are exact
// Fixed constants, so the error is the DBC resolution alone; 1e-9 as for double.
TEST(EcuApp, EngageTrackingCommandsFlowFixed) { engage_and_commands_flow<ztrack::Fixed>(1e-9); }

TEST(EcuApp, StaleVehicleStateSafeStopWithinThreePeriods) {
  Rig<double> r;
  r.engage();
  r.run(50);
  const double v_before = r.veh.v;
  CHECK(v_before > 0.3);
  r.veh.send_vehicle_state = false;
  const std::int64_t t_last = r.t;  // last VEHICLE_STATE was sent in this period
  const std::int64_t timeout = g::VehicleState<double>::kMsg.rx_timeout_us;
  std::int64_t t_seen = -1;
  for (int i = 0; i < 20 && t_seen < 0; ++i) {
    r.period();
    if (r.veh.status.state == 3) t_seen = r.t;
    // Until the timeout the last measurement is still fresh: tracking continues.
    if (r.t <= t_last + timeout) CHECK_EQUAL(2, r.veh.status.state);
  }
  CHECK(t_seen > 0);
  CHECK(t_seen - (t_last + timeout) <= 3 * kT);
  UT_PRINT(StringFromFormat("SAFE_STOP on the bus %lld us after the last VEHICLE_STATE (timeout %lld us)",
                            static_cast<long long>(t_seen - t_last), static_cast<long long>(timeout))
               .asCharString());
  CHECK_EQUAL(3, r.veh.status.reason);  // VEHICLE_STATE_TIMEOUT
  CHECK_FALSE(r.veh.status.vs_ok);
  CHECK_TRUE(r.veh.status.pose_ok);
  // SAFE_STOP: steering held, braking at the configured 2 m/s^2 after the jerk ramp.
  const double held = r.veh.steer_cmd;
  r.run(40);
  DOUBLES_EQUAL(held, r.veh.steer_cmd, 1e-9);
  DOUBLES_EQUAL(0.0, r.veh.rate_cmd, 1e-9);
  DOUBLES_EQUAL(-2.0, r.veh.accel_cmd, 0.5e-3);
  CHECK_TRUE(r.veh.accel_active);
  CHECK(r.veh.v < v_before);
  // Speed unknown: FAULT after v0 / decel + 2 s margin, brake held, latched.
  r.run(400);
  CHECK_EQUAL(4, r.veh.status.state);
  CHECK_EQUAL(3, r.veh.status.reason);
  CHECK_TRUE(r.veh.accel_active);
  CHECK_TRUE(r.veh.standstill_req);
  CHECK_FALSE(r.veh.steer_active);
  r.veh.send_vehicle_state = true;
  r.run(50);
  CHECK_EQUAL(4, r.veh.status.state);
  CHECK_EQUAL(0, r.veh.bad_frames);
}

TEST(EcuApp, StalePoseSafeStopWithinThreePeriods) {
  Rig<double> r;
  r.engage();
  r.run(50);
  r.veh.send_pose = false;
  const std::int64_t t_last = r.t;  // last POSE_XY/POSE_HEADING pair was sent in this period
  const std::int64_t timeout = g::PoseXy<double>::kMsg.rx_timeout_us;
  std::int64_t t_seen = -1;
  for (int i = 0; i < 20 && t_seen < 0; ++i) {
    r.period();
    if (r.veh.status.state == 3) t_seen = r.t;
    if (r.t <= t_last + timeout) CHECK_EQUAL(2, r.veh.status.state);
  }
  CHECK(t_seen > 0);
  // The pair is as old as its frames: the timeout is not stretched by re-pairing old frames.
  CHECK(t_seen - (t_last + timeout) <= 3 * kT);
  CHECK_EQUAL(2, r.veh.status.reason);  // POSE_TIMEOUT
  CHECK_FALSE(r.veh.status.pose_ok);
  CHECK_TRUE(r.veh.status.vs_ok);
}

TEST(EcuApp, PoseFreshnessUsesTheFramesReceiveTimestamp) {
  Rig<double> r;
  r.engage();
  r.run(5);
  const std::int64_t timeout = g::PoseXy<double>::kMsg.rx_timeout_us;
  // Received timeout - 1 ms before the step: still fresh, the ECU keeps tracking.
  for (int i = 0; i < 5; ++i) r.period_with_pose_stamp_lag(timeout - 1000);
  CHECK(r.app.state() == SupervisorState::Tracking);
  CHECK_TRUE(r.app.diagnostics().pose_fresh);
  // Received more than the timeout before the step: stale in that same step, although the
  // frames arrived in this period (the step time would have called them fresh).
  r.period_with_pose_stamp_lag(timeout + 1000);
  CHECK_FALSE(r.app.diagnostics().pose_fresh);
  CHECK(r.app.state() == SupervisorState::SafeStop);
  CHECK(r.app.reason() == Reason::PoseTimeout);
}

TEST(EcuApp, FutureReceiveTimestampCountsAsReceivedAtTheStep) {
  Rig<double> r;
  r.engage();
  for (int i = 0; i < 10; ++i) r.period_with_pose_stamp_lag(-5 * kT);  // stamped 50 ms ahead
  CHECK(r.app.state() == SupervisorState::Tracking);
  CHECK_TRUE(r.app.diagnostics().pose_fresh);
}

TEST(EcuApp, BadCrcFrameIsIgnored) {
  Rig<double> r;
  r.engage();
  r.run(5);
  const double v_meas = ztrack_test::to_double(r.app.measurement().v_m_s);
  r.veh.corrupt_next_vehicle_state = true;  // claims 55 m/s with a stale CRC
  r.period();
  CHECK_EQUAL(1U, r.app.diagnostics().rx_rejected);
  LONGS_EQUAL(1, r.app.rx_vehicle_state().crc_errors());
  CHECK(std::fabs(ztrack_test::to_double(r.app.measurement().v_m_s) - v_meas) < 0.1);
  CHECK(r.app.state() == SupervisorState::Tracking);
  r.run(5);
  CHECK(r.app.state() == SupervisorState::Tracking);
  CHECK(ztrack_test::to_double(r.ctl.last.v_m_s) < 5.0);
}

TEST(EcuApp, OutOfRangeSignalIsNotUsedAndDoesNotKeepTheInputFresh) {
  Rig<double> r;
  r.engage();
  r.run(100);
  const double steer_meas = ztrack_test::to_double(r.app.measurement().steer_rad);
  r.veh.steer_out_of_range = true;  // frames pass length/CRC/counter but not the range check
  int steps = 0;
  while (r.app.state() == SupervisorState::Tracking && steps < 20) {
    r.period();
    ++steps;
    DOUBLES_EQUAL(steer_meas, ztrack_test::to_double(r.app.measurement().steer_rad), 1e-12);
  }
  // 50 ms timeout at 10 ms periods: stale at the 6th period without a usable frame.
  CHECK_EQUAL(6, steps);
  CHECK(r.app.reason() == Reason::VehicleStateTimeout);
  CHECK_EQUAL(6U, r.app.diagnostics().rx_decode_errors);
  CHECK_EQUAL(0U, r.app.diagnostics().rx_rejected);
}

TEST(EcuApp, NanFromTheControllerNeverReachesAFrame) {
  Rig<double> r;
  r.engage();
  r.run(5);
  const double held = r.veh.steer_cmd;
  r.ctl.steer = std::numeric_limits<double>::quiet_NaN();
  r.ctl.accel = std::numeric_limits<double>::infinity();
  r.period();
  CHECK(r.app.state() == SupervisorState::SafeStop);
  CHECK(r.app.reason() == Reason::CommandNotFinite);
  CHECK_EQUAL(3, r.veh.status.state);
  CHECK_EQUAL(7, r.veh.status.reason);
  // The frames of that very period already carry the held steering, finite values.
  DOUBLES_EQUAL(held, r.veh.steer_cmd, 1e-9);
  CHECK(std::isfinite(r.veh.accel_cmd));
  CHECK(r.veh.accel_cmd <= 0.6);  // ramping down from the tracking accel
  r.run(300);
  CHECK_EQUAL(0, r.veh.bad_frames);  // no NaN / out-of-range / bad CRC in any frame
  CHECK_EQUAL(4, r.veh.status.state);  // stopped -> FAULT (fault reason)
  CHECK_EQUAL(0U, r.app.diagnostics().encode_saturations);
}

TEST(EcuApp, DisengageStopsAndReturnsToReady) {
  Rig<double> r;
  r.engage();
  r.run(100);
  CHECK(r.veh.v > 0.5);
  r.veh.engage = g::EngageReqValue::kDisengage;
  r.run(3);
  CHECK_EQUAL(3, r.veh.status.state);
  CHECK_EQUAL(1, r.veh.status.reason);  // DISENGAGE_REQUEST
  int guard = 0;
  double prev_accel = r.veh.accel_cmd;
  while (r.app.state() == SupervisorState::SafeStop && guard++ < 500) {
    r.period();
    if (r.app.state() == SupervisorState::SafeStop) {
      // Braking, ramped by the jerk limit (0.1 m/s^2 per period) down to -2 m/s^2.
      CHECK_TRUE(r.veh.accel_active);
      CHECK(r.veh.accel_cmd <= prev_accel + 1e-9);
      CHECK(r.veh.accel_cmd >= -2.0 - 1e-9);
      CHECK(prev_accel - r.veh.accel_cmd <= 0.1 + 1e-3);
      prev_accel = r.veh.accel_cmd;
    }
  }
  CHECK(guard < 500);
  DOUBLES_EQUAL(-2.0, prev_accel, 0.5e-3);
  CHECK(r.veh.v <= 0.05);  // standstill threshold
  r.run(3);
  CHECK(r.app.state() == SupervisorState::Ready);
  CHECK_EQUAL(1, r.veh.status.reason);  // last reason still reported
  CHECK_FALSE(r.veh.accel_active);
  CHECK_EQUAL(0, r.veh.bad_frames);
}

TEST(EcuApp, UnconfiguredReportsFaultInvalidConfigAndNeverCommands) {
  Rig<double> r(false);
  r.run(20);
  CHECK_EQUAL(4, r.veh.status.state);
  CHECK_EQUAL(10, r.veh.status.reason);
  CHECK_FALSE(r.veh.steer_active);
  CHECK_FALSE(r.veh.accel_active);
  CHECK_EQUAL(0, r.ctl.steps);
  EcuConfig<double> bad;
  bad.limits.max_steer_rate_rad_s = 3.0;  // beyond the DBC's +-2 rad/s
  CHECK(r.app.configure(bad) == Status::InvalidArgument);
  bad = EcuConfig<double>{};
  bad.supervisor.safe_stop_decel_m_s2 = 7.0;  // more than the limiter lets through
  CHECK(r.app.configure(bad) == Status::InvalidArgument);
}

TEST(EcuApp, ConfigureIsRefusedWhileInControl) {
  Rig<double> r;
  r.engage();
  r.run(50);
  const double steer = r.veh.steer_cmd;
  const double accel = r.veh.accel_cmd;
  CHECK(std::fabs(steer) > 0.05 && accel > 0.5);
  // A reconfiguration would reset the limiter's held output (steering and accel slewing from 0).
  CHECK(r.app.configure(EcuConfig<double>{}) == Status::NotReady);
  r.period();
  CHECK(r.app.state() == SupervisorState::Tracking);
  DOUBLES_EQUAL(steer, r.veh.steer_cmd, 1e-9);
  DOUBLES_EQUAL(accel, r.veh.accel_cmd, 1e-9);
  r.veh.engage = g::EngageReqValue::kDisengage;
  r.run(3);
  CHECK(r.app.state() == SupervisorState::SafeStop);
  CHECK(r.app.configure(EcuConfig<double>{}) == Status::NotReady);
  int guard = 0;
  while (r.app.state() == SupervisorState::SafeStop && guard++ < 500) r.period();
  CHECK(r.app.state() != SupervisorState::SafeStop);
  CHECK(r.app.configure(EcuConfig<double>{}) == Status::Ok);
  CHECK_EQUAL(0, r.veh.bad_frames);
}

TEST(EcuApp, TrajectoryDurationEndsTrackingWithoutFault) {
  Rig<double> r;
  CHECK(r.app.load_trajectory(r.ref, 500000) == Status::Ok);  // 0.5 s
  r.engage();
  const std::int64_t t0 = r.ctl.t0;
  while (r.app.state() == SupervisorState::Tracking && r.t < t0 + 1000000) {
    CHECK(r.app.load_trajectory(r.ref, 0) == Status::NotReady);  // never swapped while moving
    r.period();
  }
  LONGS_EQUAL(500000, r.t - t0);
  CHECK(r.app.reason() == Reason::TrajectoryComplete);
  int guard = 0;
  while (r.app.state() == SupervisorState::SafeStop && guard++ < 500) r.period();
  r.run(2);
  CHECK(r.app.state() == SupervisorState::Ready);
  CHECK_EQUAL(11, r.veh.status.reason);
}

// Issue 10: on a profiled route the controller reports the goal reached once stopped on it;
// the ECU holds the standstill (SAFE_STOP(GOAL_REACHED), brake and STANDSTILL_REQ) instead of
// braking past the goal, never creeps, and returns to INIT only when the engage is released.
TEST(EcuApp, GoalReachedHoldsStandstillUntilReleased) {
  Rig<double> r;
  r.engage();
  r.run(20);
  r.ctl.accel = 0.0;  // the profile's stop: the command has come down to zero
  r.run(50);
  r.veh.v = 0.0;
  r.ctl.goal = true;  // the vehicle has stopped on the goal
  r.run(3);
  CHECK(r.app.state() == SupervisorState::SafeStop);
  CHECK(r.app.reason() == Reason::GoalReached);
  const int steps = r.ctl.steps;
  for (int i = 0; i < 200; ++i) {
    r.period();
    CHECK(r.app.state() == SupervisorState::SafeStop);  // held, no FAULT, no INIT while engaged
    CHECK(r.veh.standstill_req);
    CHECK(r.veh.accel_cmd <= 0.0);
    DOUBLES_EQUAL(0.0, r.veh.v, 0.0);  // no creeping
  }
  CHECK(r.veh.accel_cmd < 0.0);  // the brake is held
  CHECK_EQUAL(steps, r.ctl.steps);  // the tracker no longer runs: nothing to creep with
  CHECK_EQUAL(15, r.veh.status.reason);
  r.veh.engage = g::EngageReqValue::kNone;  // released
  r.run(3);
  CHECK(r.app.state() == SupervisorState::Init || r.app.state() == SupervisorState::Ready);
  CHECK(r.app.reason() == Reason::GoalReached);
  CHECK_EQUAL(0, r.veh.bad_frames);
}

TEST(EcuApp, BusOffStopsWithReasonBusOff) {
  Rig<double> r;
  r.engage();
  r.run(10);
  r.app.set_bus_off(true);
  r.period();
  CHECK(r.app.state() == SupervisorState::SafeStop);
  CHECK(r.app.reason() == Reason::BusOff);
}

TEST(EcuApp, TrackerErrorsStopTracking) {
  {
    Rig<double> r;
    r.engage();
    r.ctl.status = Status::ReferenceSpeedTooLow;
    r.period();
    CHECK(r.app.reason() == Reason::TrackerError);
  }
  {
    Rig<double> r;
    r.engage();
    r.ctl.error = 2.5;  // beyond the 2 m limit
    r.period();
    CHECK(r.app.reason() == Reason::TrackerError);
  }
  {
    Rig<double> r;
    r.engage();
    r.ctl.status = Status::OutsideProvenRegion;  // tolerated for 100 steps
    r.run(100);
    CHECK(r.app.state() == SupervisorState::Tracking);
    r.period();
    CHECK(r.app.reason() == Reason::TrackerError);
  }
  {
    Rig<double> r;
    r.ctl.start_status = Status::NotReady;  // the controller refuses the trajectory
    r.run(10);
    r.veh.engage = g::EngageReqValue::kEngage;
    r.run(3);
    CHECK(r.app.reason() == Reason::TrackerError);
    CHECK(r.app.state() == SupervisorState::Fault);  // at standstill: SAFE_STOP completes at once
    CHECK_EQUAL(0, r.ctl.steps);
  }
}

TEST(EcuApp, PersistentPoseEpochMismatchIsAPoseTimeout) {
  Rig<double> r;
  r.engage();
  r.run(100);  // moving, so the stop is not complete at once
  r.veh.mismatch_epochs = true;  // XY and heading never describe the same pose
  r.run(5);
  CHECK(r.app.state() == SupervisorState::Tracking);  // within the 50 ms timeout
  r.run(5);
  CHECK(r.app.state() == SupervisorState::SafeStop);
  CHECK(r.app.reason() == Reason::PoseTimeout);
}

TEST(EcuApp, SmallTxBufferDropsTheStatusFrameAndCountsIt) {
  Rig<double> r;
  r.tx_capacity = 2;
  r.run(3);
  CHECK_EQUAL(2U, r.last_n_tx);
  CHECK_EQUAL(3U, r.app.diagnostics().tx_dropped);
  CHECK_EQUAL(0, r.veh.n_status);
  zc::Frame rx{};
  CHECK_EQUAL(0U, r.app.step(r.t + kT, &rx, 0, nullptr, 0));
}

TEST(EcuApp, StatusFrameAtItsOwnRate) {
  ztrack::hal::LoopbackLink<8> link;
  FakeController<double> ctl;
  EcuApp<double, FakeController<double>, Ref, Meas<double>> app{ctl};
  EcuConfig<double> cfg;
  cfg.status_every_n_steps = 10;  // 100 ms heartbeat
  CHECK(app.configure(cfg) == Status::Ok);
  int n_status = 0;
  for (int i = 1; i <= 100; ++i) {
    zc::Frame tx[3];
    const std::size_t n = app.step(i * kT, nullptr, 0, tx, 3);
    for (std::size_t k = 0; k < n; ++k) {
      CHECK(zc::crc_ok(tx[k]));
      if (tx[k].id == g::ControllerStatus<double>::kMsg.id) ++n_status;
    }
  }
  CHECK_EQUAL(10, n_status);
}

// ---- local safe-stop input: EcuApp::request_safe_stop

template <class S>
static void shutdown_while_tracking_brakes_to_standstill_and_never_reengages() {
  Rig<S> r;
  r.engage();
  r.run(100);
  CHECK(r.veh.v > 0.5);
  const double held = r.veh.steer_cmd;
  const int starts = r.ctl.starts;
  CHECK(r.app.request_safe_stop(Reason::Shutdown) == Status::Ok);
  CHECK(r.app.safe_stop_request() == Reason::Shutdown);
  const std::int64_t t_req = r.t;
  const double v0 = r.veh.v;
  r.period();  // acted on in the very next step, visible in that step's status frame
  CHECK_EQUAL(3, r.veh.status.state);
  CHECK_EQUAL(14, r.veh.status.reason);  // SHUTDOWN
  double prev_accel = r.veh.accel_cmd;
  int guard = 0;
  while (r.app.state() == SupervisorState::SafeStop && guard++ < 1000) {
    CHECK_TRUE(r.veh.steer_active);
    DOUBLES_EQUAL(held, r.veh.steer_cmd, 1e-4);  // steering held at its last value
    DOUBLES_EQUAL(0.0, r.veh.rate_cmd, 1e-4);
    CHECK_TRUE(r.veh.accel_active);
    CHECK(r.veh.accel_cmd <= prev_accel + 1e-6);   // never increases
    CHECK(r.veh.accel_cmd >= -2.0 - 1e-3);         // the configured 2 m/s^2
    prev_accel = r.veh.accel_cmd;
    r.period();
  }
  CHECK(guard < 1000);
  CHECK(r.app.state() == SupervisorState::Init);
  CHECK(r.app.reason() == Reason::Shutdown);
  CHECK(r.veh.v <= 0.05);
  // Stop time: v0 / 2 m/s^2 plus the jerk ramp from +1 to -2 m/s^2 (0.3 s), within 3 periods.
  const double t_stop_s = 1e-6 * static_cast<double>(r.t - t_req);
  CHECK(t_stop_s <= v0 / 2.0 + 0.3 + 0.03);
  CHECK(t_stop_s >= v0 / 2.0);
  // Never again: engage edges, perfect inputs, a service reset, an attempted clear.
  CHECK(r.app.clear_safe_stop_request() == Status::NotReady);
  r.app.reset_fault();
  CHECK(r.app.request_safe_stop(Reason::LocalStopRequest) == Status::Ok);  // cannot weaken a shutdown
  CHECK(r.app.safe_stop_request() == Reason::Shutdown);
  for (int i = 0; i < 60; ++i) {
    r.veh.engage = (i / 5) % 2 != 0 ? g::EngageReqValue::kEngage : g::EngageReqValue::kNone;
    r.period();
    CHECK(r.app.state() == SupervisorState::Init);
  }
  CHECK_EQUAL(0, r.veh.status.state);
  CHECK_EQUAL(14, r.veh.status.reason);
  CHECK_EQUAL(starts, r.ctl.starts);
  CHECK_FALSE(r.veh.accel_active);
  CHECK_FALSE(r.veh.steer_active);
  CHECK_EQUAL(0, r.veh.bad_frames);
}

TEST(EcuApp, ShutdownWhileTrackingBrakesToStandstillAndNeverReengagesDouble) {
  shutdown_while_tracking_brakes_to_standstill_and_never_reengages<double>();
}

TEST(EcuApp, ShutdownWhileTrackingBrakesToStandstillAndNeverReengagesFloat) {
  shutdown_while_tracking_brakes_to_standstill_and_never_reengages<float>();
}

TEST(EcuApp, ShutdownWhileTrackingBrakesToStandstillAndNeverReengagesFixed) {
  shutdown_while_tracking_brakes_to_standstill_and_never_reengages<ztrack::Fixed>();
}

TEST(EcuApp, LocalStopRequestHoldsOffEngagementUntilCleared) {
  Rig<double> r;
  r.engage();
  r.run(50);
  CHECK(r.app.request_safe_stop(Reason::LocalStopRequest) == Status::Ok);
  r.period();
  CHECK(r.app.state() == SupervisorState::SafeStop);
  CHECK_EQUAL(13, r.veh.status.reason);  // LOCAL_STOP_REQUEST
  int guard = 0;
  while (r.app.state() == SupervisorState::SafeStop && guard++ < 1000) r.period();
  CHECK(r.app.state() == SupervisorState::Init);
  r.veh.engage = g::EngageReqValue::kNone;
  r.run(20);
  r.veh.engage = g::EngageReqValue::kEngage;
  r.run(20);
  CHECK(r.app.state() == SupervisorState::Init);  // still held off
  CHECK(r.app.clear_safe_stop_request() == Status::Ok);
  CHECK(r.app.safe_stop_request() == Reason::None);
  r.run(10);
  CHECK(r.app.state() == SupervisorState::Ready);  // ENGAGE held through the clear does not engage
  r.veh.engage = g::EngageReqValue::kNone;
  r.run(3);
  r.veh.engage = g::EngageReqValue::kEngage;
  r.run(3);
  CHECK(r.app.state() == SupervisorState::Tracking);
  CHECK_EQUAL(2, r.ctl.starts);
}

TEST(EcuApp, LocalStopInReadySendsNoActuatorRequest) {
  Rig<double> r;
  r.run(10);
  CHECK(r.app.state() == SupervisorState::Ready);
  CHECK(r.app.request_safe_stop(Reason::LocalStopRequest) == Status::Ok);
  r.period();
  CHECK(r.app.state() == SupervisorState::Init);
  CHECK_EQUAL(0, r.veh.status.state);
  CHECK_EQUAL(13, r.veh.status.reason);
  CHECK_FALSE(r.veh.accel_active);
  CHECK_FALSE(r.veh.steer_active);
  CHECK_FALSE(r.veh.standstill_req);
}

TEST(EcuApp, RequestSafeStopRejectsOtherReasons) {
  Rig<double> r;
  r.engage();
  const Reason others[] = {Reason::None, Reason::DisengageRequest, Reason::PoseTimeout, Reason::TrackerError,
                           Reason::TrajectoryComplete, static_cast<Reason>(200)};
  for (Reason x : others) CHECK(r.app.request_safe_stop(x) == Status::InvalidArgument);
  CHECK(r.app.safe_stop_request() == Reason::None);
  r.run(5);
  CHECK(r.app.state() == SupervisorState::Tracking);
  CHECK(r.app.clear_safe_stop_request() == Status::Ok);  // nothing to clear: harmless
}

TEST(EcuApp, GearInterlockNeverReverseWhileMovingForward) {
  // The controller asks reverse (gear -1) while the vehicle still rolls forward: the output
  // stage keeps FORWARD and lets the acceleration only brake (never a reverse acceleration
  // while moving forward), counted; at standstill the reverse request passes.
  Rig<double> r;
  r.engage();
  r.veh.hold_v = true;
  r.veh.v = 1.0;
  r.ctl.gear = -1;
  r.ctl.accel = -1.0;  // reverse acceleration = braking while moving forward: allowed, gear kept
  r.run(30);
  CHECK_EQUAL(0, r.veh.gear_cmd);
  CHECK(r.veh.accel_cmd < 0.0);
  CHECK(r.app.diagnostics().gear_interlocks > 0U);
  r.ctl.accel = 0.5;  // "braking a reversing vehicle" while it moves forward: refused (0)
  r.run(30);
  CHECK_EQUAL(0, r.veh.gear_cmd);
  DOUBLES_EQUAL(0.0, r.veh.accel_cmd, 0.0);
  // At rest the reverse request passes, with its acceleration.
  r.veh.v = 0.0;
  const std::uint32_t n = r.app.diagnostics().gear_interlocks;
  r.ctl.accel = -0.5;
  r.run(30);
  CHECK_EQUAL(1, r.veh.gear_cmd);
  DOUBLES_EQUAL(-0.5, r.veh.accel_cmd, 0.5e-3);
  CHECK_EQUAL(n, r.app.diagnostics().gear_interlocks);
  // Reversing with the forward gear asked: REVERSE kept, a >= 0 (braking) only.
  r.veh.v = -1.0;
  r.ctl.gear = 1;
  r.ctl.accel = -1.0;
  r.run(30);
  CHECK_EQUAL(1, r.veh.gear_cmd);
  CHECK(r.veh.accel_cmd >= 0.0);
  CHECK_EQUAL(0, r.veh.bad_frames);
}

TEST(EcuApp, SafeStopWhileReversingBrakesInReverse) {
  Rig<double> r;
  r.engage();
  r.veh.hold_v = true;
  r.veh.v = -1.0;
  r.ctl.gear = -1;
  r.ctl.accel = -0.3;
  r.run(20);
  CHECK_EQUAL(1, r.veh.gear_cmd);
  r.veh.engage = g::EngageReqValue::kDisengage;
  r.run(60);
  CHECK(r.app.state() == SupervisorState::SafeStop);
  // Braking a reversing vehicle: a > 0 (toward standstill), gear REVERSE.
  DOUBLES_EQUAL(2.0, r.veh.accel_cmd, 0.5e-3);
  CHECK_EQUAL(1, r.veh.gear_cmd);
}

// The route channel's join hook (ecu/route_node.hpp): only while TRACKING, the controller
// restarted on the new reference at t0_us, nothing changed on a refusal.
TEST(EcuApp, JoinTrajectoryReplacesTheReferenceOnlyWhileTracking) {
  Rig<double> r;
  Ref other;
  r.run(10);
  CHECK(r.app.state() == SupervisorState::Ready);
  CHECK(r.app.join_trajectory(other, r.t, 1000000) == Status::NotReady);
  CHECK(r.app.trajectory() == &r.ref);
  r.veh.engage = g::EngageReqValue::kEngage;
  r.run(3);
  CHECK(r.app.state() == SupervisorState::Tracking);
  const int starts = r.ctl.starts;
  const std::int64_t t0 = r.app.trajectory_t0_us();
  CHECK(r.app.join_trajectory(other, r.t, -1) == Status::InvalidArgument);
  r.ctl.start_status = Status::InvalidArgument;
  CHECK(r.app.join_trajectory(other, r.t, 1000000) == Status::InvalidArgument);  // the controller's refusal
  CHECK(r.app.trajectory() == &r.ref);
  CHECK_EQUAL(t0, r.app.trajectory_t0_us());
  r.ctl.start_status = Status::Ok;
  CHECK(r.app.join_trajectory(other, r.t, 1000000) == Status::Ok);
  CHECK(r.app.trajectory() == &other);
  CHECK_EQUAL(r.t, r.app.trajectory_t0_us());
  CHECK_EQUAL(starts + 2, r.ctl.starts);
  CHECK_EQUAL(r.t, r.ctl.t0);
  r.run(5);
  CHECK(r.app.state() == SupervisorState::Tracking);  // tracking goes on, on the new reference
}

TEST(EcuApp, NegativeTrajectoryDurationIsRefusedAndKeepsNoReference) {
  Rig<double> r(false);
  CHECK(r.app.configure(EcuConfig<double>{}) == Status::Ok);
  CHECK(r.app.load_trajectory(r.ref, -1) == Status::InvalidArgument);
  r.run(20);  // inputs fresh, but no trajectory: never READY
  CHECK(r.app.state() == SupervisorState::Init);
  CHECK(r.app.load_trajectory(r.ref, 0) == Status::Ok);
  r.run(2);
  CHECK(r.app.state() == SupervisorState::Ready);
}

// CONTROLLER_STATUS.OVERRUN_COUNT carries the platform's count, saturated at the signal's 65535.
TEST(EcuApp, OverrunCountIsReportedAndSaturates) {
  using CS = g::ControllerStatus<double>;
  Rig<double> r;
  const auto sent_overruns = [&r](std::uint32_t n) {
    r.app.set_overrun_count(n);
    zc::Frame tx[3];
    const std::size_t k = r.app.step(r.t += kT, nullptr, 0, tx, 3);
    CHECK_EQUAL(3U, k);
    CHECK(tx[2].id == CS::kMsg.id);
    CHECK(zc::crc_ok(tx[2]));
    const auto v = zc::decode_raw(CS::kOverrunCount, tx[2].data);
    CHECK(v.ok());
    return v.value;
  };
  LONGS_EQUAL(0, sent_overruns(0));
  LONGS_EQUAL(7, sent_overruns(7));
  LONGS_EQUAL(65535, sent_overruns(65535));
  LONGS_EQUAL(65535, sent_overruns(65536));
  LONGS_EQUAL(65535, sent_overruns(0xFFFFFFFFU));
  CHECK_EQUAL(0U, r.app.diagnostics().encode_saturations);  // documented saturation, not counted
}

namespace {
/// Records the stage marks of EcuApp::step.
struct RecordingProbe {
  EcuStage seen[16]{};
  int n{0};
  void mark(EcuStage s) {
    if (n < 16) seen[n] = s;
    ++n;
  }
};
}  // namespace

// The stage probe (the MCU's cycle counter per stage) sees every stage once per step, in order,
// in every state: Control is marked also when no controller step runs.
TEST(EcuApp, StageProbeSeesEveryStageInOrder) {
  ztrack::hal::LoopbackLink<64> link;
  FakeController<double> ctl;
  EcuApp<double, FakeController<double>, Ref, Meas<double>, RecordingProbe> app{ctl};
  FakeVehicle<double> veh{link.b()};
  Ref ref;
  CHECK(app.configure(EcuConfig<double>{}) == Status::Ok);
  CHECK(app.load_trajectory(ref, 0) == Status::Ok);
  const EcuStage order[] = {EcuStage::Begin,  EcuStage::Receive, EcuStage::Inputs,  EcuStage::Supervise,
                            EcuStage::Control, EcuStage::Limit,  EcuStage::Transmit};
  std::int64_t t = 0;
  for (int i = 0; i < 20; ++i) {
    if (i == 12) veh.engage = g::EngageReqValue::kEngage;
    t += kT;
    veh.send_inputs(t);
    app.probe().n = 0;
    ztrack_test::ecu_period<64, 8>(app, link, t, 8);
    veh.receive();
    LONGS_EQUAL(7, app.probe().n);
    for (int k = 0; k < 7; ++k) CHECK(app.probe().seen[k] == order[k]);
  }
  CHECK(app.state() == SupervisorState::Tracking);
  CHECK(ctl.steps > 0);
}

// The receive-check state of each input is the one of its own stream.
TEST(EcuApp, RxCheckersAreThoseOfTheirStreams) {
  Rig<double> r;
  r.run(11);  // ENGAGE_REQUEST is sent every second period: last at r.t - kT
  r.veh.send_vehicle_state = false;
  r.run(2);   // VEHICLE_STATE last accepted two periods ago
  CHECK_EQUAL(g::EngageRequest<double>::kMsg.id, r.app.rx_engage().config().id);
  CHECK_EQUAL(g::PoseXy<double>::kMsg.id, r.app.rx_pose_xy().config().id);
  CHECK_EQUAL(g::PoseHeading<double>::kMsg.id, r.app.rx_pose_heading().config().id);
  CHECK_EQUAL(g::VehicleState<double>::kMsg.id, r.app.rx_vehicle_state().config().id);
  LONGS_EQUAL(r.t - kT, r.app.rx_engage().last_accept_us());
  LONGS_EQUAL(r.t, r.app.rx_pose_xy().last_accept_us());
  LONGS_EQUAL(r.t, r.app.rx_pose_heading().last_accept_us());
  LONGS_EQUAL(r.t - 2 * kT, r.app.rx_vehicle_state().last_accept_us());
}

// The smallest valid rx resynchronisation (1 good counter) and status period (every step) are
// accepted and reach the receive checks; 0 for either is refused.
TEST(EcuApp, ConfigureBoundsOfResyncAndStatusPeriod) {
  Rig<double> r(false);
  EcuConfig<double> cfg;
  cfg.resync_frames = 1;
  cfg.status_every_n_steps = 1;
  CHECK(r.app.configure(cfg) == Status::Ok);
  CHECK_EQUAL(1, r.app.rx_vehicle_state().config().resync_frames);
  CHECK_EQUAL(1, r.app.rx_pose_xy().config().resync_frames);
  cfg.resync_frames = 0;
  CHECK(r.app.configure(cfg) == Status::InvalidArgument);
  cfg.resync_frames = 1;
  cfg.status_every_n_steps = 0;
  CHECK(r.app.configure(cfg) == Status::InvalidArgument);
}

// Fault matrix row ecu_stall (docs/fault-injection.md): a step that comes more than
// max_step_gap_us (default 50 ms = 5 periods) after the previous one ends TRACKING in that step
// with STEP_DEADLINE_MISSED; a gap of exactly the limit keeps tracking.
TEST(EcuApp, StepGapAboveTheLimitIsStepDeadlineMissed) {
  Rig<double> r;
  r.engage();
  r.run(50);
  r.t += 40000;  // next step 50 ms after the previous one: at the limit, not above
  r.period();
  CHECK(r.app.state() == SupervisorState::Tracking);
  r.run(5);
  r.t += 190000;  // the process stopped for 200 ms: the next step comes 200 ms late
  r.period();
  CHECK(r.app.state() == SupervisorState::SafeStop);
  CHECK(r.app.reason() == Reason::StepDeadlineMissed);
  CHECK_EQUAL(3, r.veh.status.state);
  CHECK_EQUAL(16, r.veh.status.reason);
  r.run(40);
  DOUBLES_EQUAL(-2.0, r.veh.accel_cmd, 0.5e-3);  // braking at the configured deceleration
  r.run(400);  // a fault reason: FAULT at standstill, latched
  CHECK_EQUAL(4, r.veh.status.state);
  CHECK_EQUAL(16, r.veh.status.reason);
  CHECK_EQUAL(0, r.veh.bad_frames);
}

// A gap while not TRACKING (e.g. a stall in READY) does not trip anything.
TEST(EcuApp, StepGapOutsideTrackingIsNotAFault) {
  Rig<double> r;
  r.run(10);
  CHECK(r.app.state() == SupervisorState::Ready);
  r.t += 500000;
  r.run(3);
  CHECK(r.app.state() == SupervisorState::Ready);
  CHECK(r.app.reason() == Reason::None);
}

// max_step_gap_us must exceed the period; the pose check limits must be positive and finite.
TEST(EcuApp, StepGapAndPoseCheckConfigurationIsValidated) {
  FakeController<double> ctl;
  EcuApp<double, FakeController<double>, Ref, Meas<double>> app{ctl};
  EcuConfig<double> cfg;
  cfg.max_step_gap_us = cfg.period_us;
  CHECK(app.configure(cfg) == Status::InvalidArgument);
  cfg = EcuConfig<double>{};
  cfg.pose_check.max_position_dev_m = 0.0;
  CHECK(app.configure(cfg) == Status::InvalidArgument);
  cfg = EcuConfig<double>{};
  cfg.pose_check.max_heading_dev_rad = std::nan("");
  CHECK(app.configure(cfg) == Status::InvalidArgument);
  cfg = EcuConfig<double>{};
  cfg.pose_check.wheelbase_m = -1.0;
  CHECK(app.configure(cfg) == Status::InvalidArgument);
  cfg = EcuConfig<double>{};
  cfg.pose_check.max_interval_us = 0;
  CHECK(app.configure(cfg) == Status::InvalidArgument);
  CHECK(app.configure(EcuConfig<double>{}) == Status::Ok);
}

// Fault matrix row pose_jump: a CRC-valid pose 1 m off the prediction (previous pose advanced
// with VEHICLE_STATE's speed and steering) ends TRACKING in the step that receives it (POSE_JUMP).
template <class S>
static void pose_jump_is_a_fault(double dx_m, double dpsi_rad, bool trips) {
  Rig<S> r;
  r.engage();
  // the fake controller commands steer 0.1 rad: on a curve, so the prediction must use the yaw rate
  r.run(100);
  CHECK(r.veh.v > 0.5);
  r.veh.x_offset = dx_m;
  r.veh.psi_offset = dpsi_rad;
  r.period();
  if (trips) {
    CHECK(r.app.state() == SupervisorState::SafeStop);
    CHECK(r.app.reason() == Reason::PoseJump);
    CHECK_EQUAL(17, r.veh.status.reason);
  } else {
    CHECK(r.app.state() == SupervisorState::Tracking);
  }
  CHECK_EQUAL(0, r.veh.bad_frames);
}
TEST(EcuApp, PoseJumpOfOneMetreIsPoseJumpDouble) { pose_jump_is_a_fault<double>(1.0, 0.0, true); }
TEST(EcuApp, PoseJumpOfOneMetreIsPoseJumpFloat) { pose_jump_is_a_fault<float>(1.0, 0.0, true); }
TEST(EcuApp, PoseJumpBackwardsIsPoseJump) { pose_jump_is_a_fault<double>(-0.6, 0.0, true); }
TEST(EcuApp, HeadingJumpIsPoseJump) { pose_jump_is_a_fault<double>(0.0, 0.15, true); }
TEST(EcuApp, PoseStepBelowTheLimitsKeepsTracking) { pose_jump_is_a_fault<double>(0.3, 0.05, false); }

// Normal driving never trips the pose check: accelerating to ~4 m/s, curving both ways at the
// steering limit of the limiter, braking to a stop and standing, with uniform pose noise of
// +-5 mm / +-0.002 rad (2.5x the slalom scenario's) and the DBC quantisation, across the +-pi
// heading wrap, in double and float.
// tight: without noise and with limits of 1 cm / 2 mrad, which pass only if the prediction uses
// the speed and the yaw rate (0.0077 rad per step at 4 m/s and 0.45 rad steering).
template <class S>
static void normal_driving_never_trips_the_pose_check(bool tight = false) {
  Rig<S> r;
  if (tight) {
    EcuConfig<S> cfg;
    cfg.pose_check.max_position_dev_m = static_cast<S>(0.01);
    cfg.pose_check.max_heading_dev_rad = static_cast<S>(0.002);
    CHECK(r.app.configure(cfg) == Status::Ok);
  } else {
    r.veh.pos_noise_m = 0.005;
    r.veh.psi_noise_rad = 0.002;
  }
  r.veh.psi = 3.0;  // drives through the +-pi wrap of POSE_HEADING
  r.engage();
  for (int i = 0; i < 3000; ++i) {
    r.ctl.steer = static_cast<S>(0.45 * std::sin(static_cast<double>(i) * 0.01));
    r.ctl.accel = static_cast<S>(i < 400 ? 1.0 : (i < 2000 ? 0.0 : -1.5));  // up to 4 m/s, cruise, stop
    r.period();
    CHECK_TRUE(r.app.state() == SupervisorState::Tracking);
    if (r.app.state() != SupervisorState::Tracking) {
      UT_PRINT(StringFromFormat("left TRACKING at step %d, reason %d", i, static_cast<int>(r.app.reason()))
                   .asCharString());
      break;
    }
  }
  CHECK(r.veh.v == 0.0);  // stopped and standing at the end
}
TEST(EcuApp, NormalDrivingWithNoiseNeverTripsThePoseCheckDouble) { normal_driving_never_trips_the_pose_check<double>(); }
TEST(EcuApp, NormalDrivingWithNoiseNeverTripsThePoseCheckFloat) { normal_driving_never_trips_the_pose_check<float>(); }
TEST(EcuApp, PosePredictionIsAccurateToAFewMillimetres) { normal_driving_never_trips_the_pose_check<double>(true); }

// Mutation survivors of scripts/mutate (docs/mutation-testing.md): the documented defaults of the
// configuration, the inclusive and exclusive bounds of configure(), and a fresh app's diagnostics.
TEST(EcuApp, ConfigurationDefaultsAreTheDocumentedOnes) {
  const EcuConfig<double> d;
  CHECK_EQUAL(10000, d.period_us);  // 100 Hz
  CHECK_EQUAL(2, d.resync_frames);
  CHECK_EQUAL(3, d.max_consecutive_counter_errors);
  CHECK_EQUAL(100, d.max_outside_region_steps);
  CHECK_EQUAL(1U, d.status_every_n_steps);
  CHECK_EQUAL(50000, d.max_step_gap_us);
  DOUBLES_EQUAL(2.0, d.tracking_error_limit_m, 0.0);
  CHECK_EQUAL(100000, d.pose_check.max_interval_us);
  CHECK_EQUAL(2000000, d.supervisor.safe_stop_margin_us);
  CHECK_EQUAL(3U, (EcuApp<double, FakeController<double>, Ref, Meas<double>>::kMaxTxPerStep));
}

TEST(EcuApp, ConfigureBoundsAreInclusiveWhereDocumented) {
  FakeController<double> ctl;
  EcuApp<double, FakeController<double>, Ref, Meas<double>> app{ctl};
  EcuConfig<double> c;
  c.period_us = 100000;  // 100 ms: the longest period accepted
  c.max_step_gap_us = 200000;
  CHECK(app.configure(c) == Status::Ok);
  c.period_us = 100001;
  CHECK(app.configure(c) == Status::InvalidArgument);
  c = EcuConfig<double>{};
  c.tracking_error_limit_m = 0.0;  // > 0
  CHECK(app.configure(c) == Status::InvalidArgument);
  c = EcuConfig<double>{};
  c.supervisor.safe_stop_decel_m_s2 = -c.limits.min_accel_m_s2;  // the largest braking the limiter allows
  CHECK(app.configure(c) == Status::Ok);
  c = EcuConfig<double>{};
  c.pose_check.max_interval_us = 0;  // > 0
  CHECK(app.configure(c) == Status::InvalidArgument);
  c.pose_check.max_interval_us = 1;
  CHECK(app.configure(c) == Status::Ok);
  double PoseCheckConfig<double>::*open_bounds[] = {&PoseCheckConfig<double>::max_position_dev_m,
                                                    &PoseCheckConfig<double>::max_heading_dev_rad,
                                                    &PoseCheckConfig<double>::wheelbase_m};
  for (auto f : open_bounds) {  // each > 0
    c = EcuConfig<double>{};
    c.pose_check.*f = 0.0;
    CHECK(app.configure(c) == Status::InvalidArgument);
    c.pose_check.*f = 1e-6;
    CHECK(app.configure(c) == Status::Ok);
  }
}

TEST(EcuApp, FreshAppDiagnosticsAreZeroAndCountEveryStep) {
  Rig<double> r;
  CHECK_EQUAL(0U, r.app.diagnostics().steps);
  CHECK_EQUAL(0U, r.app.diagnostics().gear_interlocks);
  CHECK_FALSE(r.app.diagnostics().standstill_req);
  r.run(7);
  CHECK_EQUAL(7U, r.app.diagnostics().steps);
  CHECK_FALSE(r.app.diagnostics().standstill_req);  // INIT/READY: no standstill request
  r.veh.engage = g::EngageReqValue::kEngage;
  r.run(5);
  CHECK(r.app.state() == SupervisorState::Tracking);
  CHECK_FALSE(r.app.diagnostics().standstill_req);
  CHECK_FALSE(r.veh.standstill_req);
  CHECK_EQUAL(0U, r.app.diagnostics().gear_interlocks);
}
