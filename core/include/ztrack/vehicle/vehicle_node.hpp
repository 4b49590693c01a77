// The vehicle side of the ztrack CAN protocol, freestanding (no heap, no OS): publishes
// ENGAGE_REQUEST, VEHICLE_STATE, POSE_XY and POSE_HEADING (alive counters, CRCs, one
// epoch per pose) from the sensed plant state, and turns the ECU's STEERING_CMD,
// ACCEL_CMD and CONTROLLER_STATUS, through the same receive table and checks as the
// ECU's inputs (can/rx_table.hpp: length, CRC, alive counter, age), into the command
// the actuators apply: the ECU's request while it is fresh and active, coasting while
// the ECU requests nothing, and the vehicle's own fallback braking once the commands
// are older than the command timeout (docs/protocol.md, "Vehicle").
//
// The host simulator's CAN vehicle (sim/vehicle_can_node.cpp) and the firmware's
// ECU-in-the-loop run (platform/cortex-m) both use it. Time is integer microseconds.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/can/rx_table.hpp"
#include "ztrack/can/signal.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace vehicle {

/// What the vehicle's sensors and localisation report (rear-axle pose, speed, steering angle).
template <class S>
struct SensedState {
  S x_m{};
  S y_m{};
  S psi_rad{};
  S v_m_s{};
  S steer_rad{};
};

/// Parameters of the vehicle node.
template <class S>
struct VehicleNodeConfig {
  std::int64_t cmd_timeout_us{50000};      ///< older ECU commands are not applied (> 0)
  S fallback_brake_m_s2{c<S>(2.0)};        ///< the vehicle's own braking without a fresh command (> 0)
  S standstill_speed_m_s{c<S>(0.05)};      ///< at or below this, STANDSTILL_REQ holds the brake (> 0)
  std::uint32_t engage_every_n{2};         ///< ENGAGE_REQUEST every n publications (>= 1; 20 ms at 10 ms)
  std::uint8_t max_consecutive_counter_errors{3};
  std::uint8_t resync_frames{2};
};

/// What one publication sends.
struct PublishRequest {
  can::gen::EngageReqValue engage{can::gen::EngageReqValue::kNone};  ///< ENGAGE_REQ (when due)
  bool vehicle_state{true};  ///< send VEHICLE_STATE (false: a test stops it)
  bool pose{true};           ///< send POSE_XY and POSE_HEADING (false: a test stops them)
};

/// Decoded STEERING_CMD.
template <class S>
struct SteeringValues {
  bool active{false};
  S angle_rad{};
  S rate_rad_s{};
};
/// Decoded ACCEL_CMD.
template <class S>
struct AccelValues {
  bool active{false};
  bool standstill{false};
  S accel_m_s2{};
  std::int8_t gear{1};  ///< GEAR_REQ: +1 FORWARD, -1 REVERSE
};
/// Decoded CONTROLLER_STATUS (DBC values; -1 before any).
struct EcuStatusValues {
  int state{-1};
  int fault{-1};
};

/// The last decoded value of every vehicle input.
template <class S>
struct VehicleRxValues {
  SteeringValues<S> steering{};
  AccelValues<S> accel{};
  EcuStatusValues status{};
};

/// Row indices of the vehicle's receive table.
enum VehicleRxRow : std::size_t { kRxSteeringCmd = 0, kRxAccelCmd = 1, kRxControllerStatus = 2 };

/// The vehicle's receive table: the ECU's three frames (no DBC timeout: the node's command timeout).
template <class S>
struct VehicleRxSpec {
  using Values = VehicleRxValues<S>;
  using StCmd = can::gen::SteeringCmd<S>;
  using AcCmd = can::gen::AccelCmd<S>;
  using CtlSt = can::gen::ControllerStatus<S>;

  /// STEERING_CMD: active flag, angle, rate.
  static bool decode_steering(const std::array<std::uint8_t, 8>& d, Values& v) {
    const auto act = can::decode_raw(StCmd::kSteerReqActive, d);
    const auto ang = can::decode(StCmd::kSteerAngleCmd, d);
    const auto rate = can::decode(StCmd::kSteerRateCmd, d);
    if (!act.ok() || !ang.ok() || !rate.ok()) return false;
    v.steering = SteeringValues<S>{act.value == 1, ang.value, rate.value};
    return true;
  }
  /// ACCEL_CMD: active flag, standstill hold, gear (raw 2 and 3 refused), acceleration.
  static bool decode_accel(const std::array<std::uint8_t, 8>& d, Values& v) {
    const auto act = can::decode_raw(AcCmd::kAccelReqActive, d);
    const auto hold = can::decode_raw(AcCmd::kStandstillReq, d);
    const auto gear = can::decode_raw(AcCmd::kGearReq, d);
    const auto acc = can::decode(AcCmd::kAccelReq, d);
    if (!act.ok() || !hold.ok() || !gear.ok() || !acc.ok()) return false;
    v.accel = AccelValues<S>{act.value == 1, hold.value == 1, acc.value, gear.value == 1 ? std::int8_t(-1) : std::int8_t(1)};
    return true;
  }
  /// CONTROLLER_STATUS: supervisor state and fault code.
  static bool decode_status(const std::array<std::uint8_t, 8>& d, Values& v) {
    const auto st = can::decode_raw(CtlSt::kSupervisorState, d);
    const auto fc = can::decode_raw(CtlSt::kFaultCode, d);
    if (!st.ok() || !fc.ok()) return false;
    v.status = EcuStatusValues{static_cast<int>(st.value), static_cast<int>(fc.value)};
    return true;
  }

  static constexpr std::array<can::RxRow<Values>, 3> kRows{{
      {StCmd::kMsg, &decode_steering},
      {AcCmd::kMsg, &decode_accel},
      {CtlSt::kMsg, &decode_status},
  }};
};

/// The command the vehicle's actuators apply this instant.
template <class S>
struct VehicleCommand {
  bool steer_active{false};   ///< a fresh, active STEERING_CMD
  S steer_rad{};              ///< its angle (0 when not active)
  S steer_rate_rad_s{};       ///< its rate (0 when not active or stale)
  S accel_m_s2{};             ///< requested, 0 (coast), or the fallback braking (signed dv/dt)
  std::int8_t gear{1};        ///< gear to engage at standstill: GEAR_REQ, else that of the motion
  bool fallback_braking{false};  ///< no fresh ACCEL_CMD: the vehicle brakes by itself
};

/// The vehicle as a CAN node.
template <class S>
class VehicleNode {
 public:
  using Engage = can::gen::EngageRequest<S>;
  using PoseXy = can::gen::PoseXy<S>;
  using PoseHd = can::gen::PoseHeading<S>;
  using VehState = can::gen::VehicleState<S>;

  /// Frames publish() writes at most.
  static constexpr std::size_t kMaxTxPerPublication = 4;

  /// Validates and stores the parameters and re-arms the receive checks; InvalidArgument (unchanged) if out of range.
  Status configure(const VehicleNodeConfig<S>& cfg) {
    if (cfg.cmd_timeout_us <= 0 || !(cfg.fallback_brake_m_s2 > S(0)) || !m::isfinite(cfg.fallback_brake_m_s2) ||
        !(cfg.standstill_speed_m_s > S(0)) || !m::isfinite(cfg.standstill_speed_m_s) || cfg.engage_every_n < 1 ||
        cfg.resync_frames < 1) {
      return Status::InvalidArgument;
    }
    cfg_ = cfg;
    rx_.configure(cfg.max_consecutive_counter_errors, cfg.resync_frames, cfg.cmd_timeout_us);
    return Status::Ok;
  }

  /// One publication from the sensed state: ENGAGE_REQUEST (every engage_every_n-th), VEHICLE_STATE,
  /// POSE_XY, POSE_HEADING (heading wrapped to [-pi, pi]) as requested, sealed, into out; returns how
  /// many were written (at most cap; frames beyond it are counted in tx_dropped()).
  std::size_t publish(const SensedState<S>& s, const PublishRequest& req, can::Frame* out, std::size_t cap) {
    std::size_t n = 0;
    if (pub_count_ % cfg_.engage_every_n == 0U) {
      can::Frame f = can::blank_frame(Engage::kMsg);
      can::encode_raw(Engage::kEngageReq, static_cast<std::int64_t>(req.engage), f.data);
      n += put(f, ctr_engage_, out, n, cap);
    }
    if (req.vehicle_state) {
      can::Frame f = can::blank_frame(VehState::kMsg);
      can::encode(VehState::kVehicleSpeed, s.v_m_s, f.data);
      can::encode(VehState::kSteerAngle, s.steer_rad, f.data);
      n += put(f, ctr_state_, out, n, cap);
    }
    if (req.pose) {
      can::Frame f = can::blank_frame(PoseXy::kMsg);
      can::encode_raw(PoseXy::kPoseEpoch, epoch_, f.data);
      can::encode(PoseXy::kPoseX, s.x_m, f.data);
      can::encode(PoseXy::kPoseY, s.y_m, f.data);
      n += put(f, ctr_xy_, out, n, cap);
      can::Frame h = can::blank_frame(PoseHd::kMsg);
      can::encode_raw(PoseHd::kPoseEpoch, epoch_, h.data);
      can::encode(PoseHd::kPoseHeading, m::wrap_pi(s.psi_rad), h.data);
      can::encode_raw(PoseHd::kPoseValid, static_cast<std::int64_t>(can::gen::PoseValidValue::kValid), h.data);
      n += put(h, ctr_hd_, out, n, cap);
    }
    epoch_ = static_cast<std::uint8_t>((epoch_ + 1U) % 16U);
    ++pub_count_;
    return n;
  }

  /// Checks and decodes one frame from the ECU (received by now_us); returns its VehicleRxRow, or
  /// RxTable::kNone if it was not used (unknown id, failed check, out-of-range signal: counted).
  std::size_t receive(const can::Frame& f, std::int64_t now_us) { return rx_.consume(f, now_us); }

  /// The command to apply at now_us for the measured speed v_m_s: the ECU's fresh request and
  /// its gear (the standstill hold brakes at the fallback level once |v| <= standstill speed), 0
  /// acceleration while ACCEL_CMD is fresh but inactive, the fallback braking when it is stale;
  /// every braking acts against the motion (a > 0 while reversing), and without a request the
  /// gear is that of the motion.
  VehicleCommand<S> command(std::int64_t now_us, S v_m_s) const {
    const VehicleRxValues<S>& v = rx_.values();
    VehicleCommand<S> c;
    const bool steer_fresh = rx_.fresh(kRxSteeringCmd, now_us);
    const bool accel_fresh = rx_.fresh(kRxAccelCmd, now_us);
    c.steer_active = steer_fresh && v.steering.active;
    c.steer_rad = c.steer_active ? v.steering.angle_rad : S(0);
    c.steer_rate_rad_s = c.steer_active ? v.steering.rate_rad_s : S(0);
    const bool reversing = v_m_s < S(0);
    const S brake = reversing ? cfg_.fallback_brake_m_s2 : -cfg_.fallback_brake_m_s2;
    c.gear = reversing ? std::int8_t(-1) : std::int8_t(1);
    if (accel_fresh && v.accel.active) {
      c.accel_m_s2 = v.accel.standstill && m::abs(v_m_s) <= cfg_.standstill_speed_m_s ? brake : v.accel.accel_m_s2;
      c.gear = v.accel.gear;
    } else if (accel_fresh) {
      c.accel_m_s2 = S(0);  // no request: coast
    } else {
      c.accel_m_s2 = brake;  // commands lost: the vehicle brakes by itself
      c.fallback_braking = true;
    }
    return c;
  }

  /// The last decoded ECU frames (each the last one that passed its checks).
  const VehicleRxValues<S>& received() const { return rx_.values(); }
  /// Receive-check state of row i (VehicleRxRow).
  const can::RxChecker& checker(std::size_t i) const { return rx_.checker(i); }
  /// Frame counters of the receive side.
  const can::RxCounters& rx_counters() const { return rx_.counters(); }
  /// CRC failures over the three inputs.
  std::uint32_t rx_crc_errors() const {
    return rx_.checker(kRxSteeringCmd).crc_errors() + rx_.checker(kRxAccelCmd).crc_errors() +
           rx_.checker(kRxControllerStatus).crc_errors();
  }
  /// Publications so far.
  std::uint32_t publications() const { return pub_count_; }
  /// Frames publish() could not write for lack of room.
  std::uint32_t tx_dropped() const { return tx_dropped_; }

 private:
  std::size_t put(can::Frame& f, std::uint8_t& ctr, can::Frame* out, std::size_t n, std::size_t cap) {
    can::seal(f, ctr);
    ctr = can::next_counter(ctr);
    if (out == nullptr || n >= cap) {
      ++tx_dropped_;
      return 0;
    }
    out[n] = f;
    return 1;
  }

  VehicleNodeConfig<S> cfg_{};
  can::RxTable<VehicleRxSpec<S>> rx_{};
  std::uint32_t pub_count_{0};
  std::uint32_t tx_dropped_{0};
  std::uint8_t ctr_engage_{0};
  std::uint8_t ctr_state_{0};
  std::uint8_t ctr_xy_{0};
  std::uint8_t ctr_hd_{0};
  std::uint8_t epoch_{0};
};

}  // namespace vehicle
}  // namespace ztrack
