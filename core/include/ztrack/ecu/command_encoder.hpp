// The ECU's transmit side: STEERING_CMD, ACCEL_CMD and CONTROLLER_STATUS from the
// limited command and the supervisor's report, each with its alive counter (mod 16)
// and E2E CRC (docs/protocol.md). Encoding saturates inside the DBC ranges and never
// writes an undefined value; a saturation other than the documented TRACKING_ERROR
// clamp is counted (it should stay 0).
#pragma once

#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/can/signal.hpp"
#include "ztrack/ecu/actuator_limiter.hpp"
#include "ztrack/ecu/supervisor.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace ecu {

/// What CONTROLLER_STATUS reports.
template <class S>
struct StatusReport {
  SupervisorState state{SupervisorState::Init};
  Reason reason{Reason::None};
  S tracking_error_m{};       ///< saturated at the signal's 65.535 m (documented)
  std::uint32_t overruns{0};  ///< saturated at the signal's maximum
  bool pose_ok{false};
  bool vehicle_state_ok{false};
  bool engage_request_ok{false};
};

/// Encoder of the ECU's three frames; owns their alive counters.
template <class S>
class CommandEncoder {
 public:
  using StCmd = can::gen::SteeringCmd<S>;
  using AcCmd = can::gen::AccelCmd<S>;
  using CtlStatus = can::gen::ControllerStatus<S>;

  /// STEERING_CMD: STEER_REQ_ACTIVE, STEER_ANGLE_CMD, STEER_RATE_CMD.
  can::Frame steering(const LimitedCommand<S>& c, bool active) {
    can::Frame f = can::blank_frame(StCmd::kMsg);
    count(can::encode_raw(StCmd::kSteerReqActive, active ? 1 : 0, f.data));
    count(can::encode(StCmd::kSteerAngleCmd, c.steer_rad, f.data));
    count(can::encode(StCmd::kSteerRateCmd, c.steer_rate_rad_s, f.data));
    seal(f, ctr_steer_);
    return f;
  }

  /// ACCEL_CMD: ACCEL_REQ_ACTIVE, STANDSTILL_REQ, GEAR_REQ (0 forward, 1 reverse), ACCEL_REQ.
  can::Frame accel(const LimitedCommand<S>& c, bool active, bool standstill) {
    can::Frame f = can::blank_frame(AcCmd::kMsg);
    count(can::encode_raw(AcCmd::kAccelReqActive, active ? 1 : 0, f.data));
    count(can::encode_raw(AcCmd::kStandstillReq, standstill ? 1 : 0, f.data));
    count(can::encode_raw(AcCmd::kGearReq, c.gear < 0 ? 1 : 0, f.data));
    count(can::encode(AcCmd::kAccelReq, c.accel_m_s2, f.data));
    seal(f, ctr_accel_);
    return f;
  }

  /// CONTROLLER_STATUS: supervisor state and reason, tracking error, overruns, input flags.
  can::Frame status(const StatusReport<S>& r) {
    can::Frame f = can::blank_frame(CtlStatus::kMsg);
    count(can::encode_raw(CtlStatus::kSupervisorState, static_cast<std::int64_t>(r.state), f.data));
    count(can::encode_raw(CtlStatus::kFaultCode, static_cast<std::int64_t>(r.reason), f.data));
    // Saturation at 65.535 m is the documented behaviour of TRACKING_ERROR, not counted.
    can::encode(CtlStatus::kTrackingError, m::clamp(r.tracking_error_m, S(0), CtlStatus::kTrackingError.max), f.data);
    can::encode_raw(CtlStatus::kOverrunCount, static_cast<std::int64_t>(r.overruns), f.data);
    count(can::encode_raw(CtlStatus::kPoseOk, r.pose_ok ? 1 : 0, f.data));
    count(can::encode_raw(CtlStatus::kVehicleStateOk, r.vehicle_state_ok ? 1 : 0, f.data));
    count(can::encode_raw(CtlStatus::kEngageRequestOk, r.engage_request_ok ? 1 : 0, f.data));
    seal(f, ctr_status_);
    return f;
  }

  /// Signal encodes that saturated or were not finite (the documented TRACKING_ERROR clamp excepted).
  std::uint32_t saturations() const { return saturations_; }

 private:
  void count(Status s) {
    if (s != Status::Ok) ++saturations_;
  }
  static void seal(can::Frame& f, std::uint8_t& ctr) {
    can::seal(f, ctr);
    ctr = can::next_counter(ctr);
  }

  std::uint8_t ctr_steer_{0};
  std::uint8_t ctr_accel_{0};
  std::uint8_t ctr_status_{0};
  std::uint32_t saturations_{0};
};

}  // namespace ecu
}  // namespace ztrack
