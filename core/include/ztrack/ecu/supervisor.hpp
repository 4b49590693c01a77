// ECU supervisor: the state machine that decides whether the tracker may command
// the vehicle (docs/protocol.md, "Supervisor").
//
//   INIT --(trajectory loaded, inputs fresh)--> READY --(engage edge)--> TRACKING
//   READY --(inputs lost)--> INIT
//   TRACKING --(disengage, stale/invalid input, tracker error, bus-off, end, step gap, pose jump)--> SAFE_STOP
//   TRACKING --(the controller stopped on the goal of a profiled route)--> SAFE_STOP(GOAL_REACHED)
//   SAFE_STOP --(standstill, non-fault reason but GOAL_REACHED)--> INIT
//   SAFE_STOP(GOAL_REACHED) at standstill: holds the standstill until the engage request is
//   released (not ENGAGE), then INIT
//   SAFE_STOP --(standstill or stop time exceeded, fault reason)--> FAULT (latched)
//   INIT/READY --(invalid configuration)--> FAULT
//   TRACKING --(local stop request)--> SAFE_STOP;  READY --(local stop request)--> INIT
//   INIT --(local stop request)--> stays INIT (no READY while the request is active)
// Time is an explicit argument in integer microseconds.
#pragma once

#include <cstdint>

#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace ecu {

/// Supervisor state; values are the DBC's CONTROLLER_STATUS.SUPERVISOR_STATE table.
enum class SupervisorState : std::uint8_t { Init = 0, Ready = 1, Tracking = 2, SafeStop = 3, Fault = 4 };

/// Reason of the last SAFE_STOP or FAULT; values are the DBC's CONTROLLER_STATUS.FAULT_CODE table.
enum class Reason : std::uint8_t {
  None = 0,
  DisengageRequest = 1,
  PoseTimeout = 2,
  VehicleStateTimeout = 3,
  EngageRequestTimeout = 4,
  LocalisationInvalid = 5,
  TrackerError = 6,
  CommandNotFinite = 7,
  BusOff = 8,
  SafeStopTimeout = 9,
  InvalidConfig = 10,
  TrajectoryComplete = 11,
  EngageRequestInvalid = 12,
  LocalStopRequest = 13,  ///< the platform's stop switch (EcuApp::request_safe_stop), clearable
  Shutdown = 14,          ///< the ECU is shutting down (EcuApp::request_safe_stop), never cleared
  GoalReached = 15,       ///< stopped on the goal of a profiled route: standstill held until released
  StepDeadlineMissed = 16,///< two consecutive steps further apart than EcuConfig::max_step_gap_us (CPU starvation)
  PoseJump = 17,          ///< a pose off the one predicted from the previous pose and the vehicle state (EcuConfig::pose_check)
};

/// Stable upper-case name of a state, as in the DBC value table.
constexpr const char* to_string(SupervisorState s) {
  switch (s) {
    case SupervisorState::Init: return "INIT";
    case SupervisorState::Ready: return "READY";
    case SupervisorState::Tracking: return "TRACKING";
    case SupervisorState::SafeStop: return "SAFE_STOP";
    case SupervisorState::Fault: return "FAULT";
  }
  return "UNKNOWN";
}

/// Stable upper-case name of a reason, as in the DBC value table.
constexpr const char* to_string(Reason r) {
  switch (r) {
    case Reason::None: return "NONE";
    case Reason::DisengageRequest: return "DISENGAGE_REQUEST";
    case Reason::PoseTimeout: return "POSE_TIMEOUT";
    case Reason::VehicleStateTimeout: return "VEHICLE_STATE_TIMEOUT";
    case Reason::EngageRequestTimeout: return "ENGAGE_REQUEST_TIMEOUT";
    case Reason::LocalisationInvalid: return "LOCALISATION_INVALID";
    case Reason::TrackerError: return "TRACKER_ERROR";
    case Reason::CommandNotFinite: return "COMMAND_NOT_FINITE";
    case Reason::BusOff: return "BUS_OFF";
    case Reason::SafeStopTimeout: return "SAFE_STOP_TIMEOUT";
    case Reason::InvalidConfig: return "INVALID_CONFIG";
    case Reason::TrajectoryComplete: return "TRAJECTORY_COMPLETE";
    case Reason::EngageRequestInvalid: return "ENGAGE_REQUEST_INVALID";
    case Reason::LocalStopRequest: return "LOCAL_STOP_REQUEST";
    case Reason::Shutdown: return "SHUTDOWN";
    case Reason::GoalReached: return "GOAL_REACHED";
    case Reason::StepDeadlineMissed: return "STEP_DEADLINE_MISSED";
    case Reason::PoseJump: return "POSE_JUMP";
  }
  return "UNKNOWN";
}

/// True for the reasons a local safe-stop request may carry (LocalStopRequest, Shutdown).
constexpr bool is_local_stop(Reason r) { return r == Reason::LocalStopRequest || r == Reason::Shutdown; }

/// True for reasons that end in FAULT (everything but None, a driver disengage, the trajectory's end,
/// the goal reached and a local stop request).
constexpr bool is_fault(Reason r) {
  return r != Reason::None && r != Reason::DisengageRequest && r != Reason::TrajectoryComplete &&
         r != Reason::GoalReached && !is_local_stop(r);
}

/// The driver's engage request (ENGAGE_REQUEST.ENGAGE_REQ).
enum class EngageRequest : std::uint8_t { None = 0, Engage = 1, Disengage = 2, Invalid = 3 };

/// Stable upper-case name of an engage request, as in the DBC value table.
constexpr const char* to_string(EngageRequest r) {
  switch (r) {
    case EngageRequest::None: return "NONE";
    case EngageRequest::Engage: return "ENGAGE";
    case EngageRequest::Disengage: return "DISENGAGE";
    case EngageRequest::Invalid: return "INVALID";
  }
  return "UNKNOWN";
}

/// Supervisor parameters.
template <class S>
struct SupervisorConfig {
  S safe_stop_decel_m_s2{c<S>(2.0)};     ///< deceleration commanded in SAFE_STOP (> 0)
  S standstill_speed_m_s{c<S>(0.05)};    ///< |v| at or below this is standstill (> 0)
  std::int64_t safe_stop_margin_us{2000000};  ///< allowed time beyond v0 / decel to reach standstill (> 0)
};

/// True if every supervisor parameter is finite and in range.
template <class S>
bool validate(const SupervisorConfig<S>& c) {
  return m::isfinite(c.safe_stop_decel_m_s2) && m::isfinite(c.standstill_speed_m_s) &&
         c.safe_stop_decel_m_s2 > S(0) && c.standstill_speed_m_s > S(0) && c.safe_stop_margin_us > 0;
}

/// What the supervisor looks at each step.
template <class S>
struct SupervisorInputs {
  bool config_valid{true};
  bool trajectory_loaded{false};
  bool pose_fresh{false};
  bool vehicle_state_fresh{false};
  bool engage_fresh{false};
  bool localisation_valid{false};
  bool bus_off{false};
  bool trajectory_complete{false};
  EngageRequest engage_req{EngageRequest::None};
  Reason local_stop{Reason::None};  ///< active local stop request (None, LocalStopRequest or Shutdown)
  S v_m_s{};  ///< measured speed, used only if vehicle_state_fresh
};

/// The supervisor state machine (docs/protocol.md).
template <class S>
class Supervisor {
 public:
  /// Stores the parameters; InvalidArgument (and the next step goes to FAULT) if they are out of range.
  Status configure(const SupervisorConfig<S>& cfg) {
    if (!validate(cfg)) {
      config_ok_ = false;
      return Status::InvalidArgument;
    }
    cfg_ = cfg;
    config_ok_ = true;
    return Status::Ok;
  }

  /// Advances the state machine at now_us on inputs `in`; returns the resulting state.
  SupervisorState step(std::int64_t now_us, const SupervisorInputs<S>& in) {
    entered_tracking_ = false;
    if (in.vehicle_state_fresh && m::isfinite(in.v_m_s)) last_speed_m_s_ = m::abs(in.v_m_s);
    // Arming: engaging needs a fresh released (NONE or DISENGAGE) request first; never while a
    // local stop is requested, so an ENGAGE held through the request does not engage on its clear.
    const bool local_stop = is_local_stop(in.local_stop);
    if (!in.engage_fresh || local_stop) {
      armed_ = false;
    } else if (in.engage_req == EngageRequest::None || in.engage_req == EngageRequest::Disengage) {
      armed_ = true;
    }
    const bool config_valid = in.config_valid && config_ok_;
    const bool inputs_ok = in.pose_fresh && in.vehicle_state_fresh && in.engage_fresh && in.localisation_valid &&
                           !in.bus_off;
    switch (state_) {
      case SupervisorState::Init:
        if (!config_valid) {
          enter_fault(Reason::InvalidConfig, false);
        } else if (local_stop) {
          reason_ = in.local_stop;  // reported: why INIT does not become READY
        } else if (in.trajectory_loaded && inputs_ok) {
          state_ = SupervisorState::Ready;
        }
        break;
      case SupervisorState::Ready:
        if (!config_valid) {
          enter_fault(Reason::InvalidConfig, false);
        } else if (local_stop) {
          state_ = SupervisorState::Init;  // not in control: nothing to stop, just no engagement
          reason_ = in.local_stop;
        } else if (!(in.trajectory_loaded && inputs_ok)) {
          state_ = SupervisorState::Init;
        } else if (armed_ && in.engage_req == EngageRequest::Engage) {
          state_ = SupervisorState::Tracking;
          reason_ = Reason::None;
          armed_ = false;
          entered_tracking_ = true;
        }
        break;
      case SupervisorState::Tracking: {
        const Reason r = tracking_reason(in, config_valid);
        if (r != Reason::None) enter_safe_stop(now_us, r);
        break;
      }
      case SupervisorState::SafeStop: {
        const Reason r = tracking_reason(in, config_valid);
        if (is_fault(r) && !is_fault(reason_)) reason_ = r;  // a fault overrides a disengage
        safe_stop_progress(now_us, in);
        break;
      }
      case SupervisorState::Fault: break;  // latched
    }
    return state_;
  }

  /// Reports a fault found after step() in the same period (tracker output): TRACKING -> SAFE_STOP(r).
  void trip(std::int64_t now_us, Reason r) {
    if (state_ == SupervisorState::Tracking) {
      enter_safe_stop(now_us, r);
    } else if (state_ == SupervisorState::SafeStop && is_fault(r) && !is_fault(reason_)) {
      reason_ = r;
    }
  }

  /// Leaves FAULT (and any state) for INIT: power cycle / service reset only.
  void reset() {
    state_ = SupervisorState::Init;
    reason_ = Reason::None;
    armed_ = false;
    fault_while_in_control_ = false;
  }

  /// Current state.
  SupervisorState state() const { return state_; }
  /// Reason of the last SAFE_STOP/FAULT (None until one happens, cleared on engage).
  Reason reason() const { return reason_; }
  /// True in the step in which READY -> TRACKING happened (start the controller).
  bool entered_tracking() const { return entered_tracking_; }
  /// True if the supervisor has (or had, before FAULT) control of the vehicle: TRACKING, SAFE_STOP, FAULT after SAFE_STOP.
  bool in_control() const {
    return state_ == SupervisorState::Tracking || state_ == SupervisorState::SafeStop ||
           (state_ == SupervisorState::Fault && fault_while_in_control_);
  }
  /// True once SAFE_STOP / FAULT has seen standstill (hold the brake).
  bool standstill_reached() const { return standstill_; }
  /// The parameters in use.
  const SupervisorConfig<S>& config() const { return cfg_; }

 private:
  /// Highest-priority reason to leave TRACKING for the given inputs (None: keep tracking).
  Reason tracking_reason(const SupervisorInputs<S>& in, bool config_valid) const {
    if (in.bus_off) return Reason::BusOff;
    if (!config_valid) return Reason::InvalidConfig;
    if (!in.vehicle_state_fresh) return Reason::VehicleStateTimeout;
    if (!in.pose_fresh) return Reason::PoseTimeout;
    if (!in.localisation_valid) return Reason::LocalisationInvalid;
    if (!in.engage_fresh) return Reason::EngageRequestTimeout;
    if (in.engage_req == EngageRequest::Invalid) return Reason::EngageRequestInvalid;
    if (is_local_stop(in.local_stop)) return in.local_stop;
    if (in.engage_req == EngageRequest::Disengage) return Reason::DisengageRequest;
    if (in.trajectory_complete) return Reason::TrajectoryComplete;
    return Reason::None;
  }

  void enter_safe_stop(std::int64_t now_us, Reason r) {
    state_ = SupervisorState::SafeStop;
    reason_ = r;
    stop_entry_us_ = now_us;
    stop_v0_m_s_ = last_speed_m_s_;
    standstill_ = false;
  }

  void enter_fault(Reason r, bool in_control) {
    state_ = SupervisorState::Fault;
    reason_ = r;
    fault_while_in_control_ = in_control;
  }

  void safe_stop_progress(std::int64_t now_us, const SupervisorInputs<S>& in) {
    const bool speed_known = in.vehicle_state_fresh && m::isfinite(in.v_m_s);
    if (speed_known && m::abs(in.v_m_s) <= cfg_.standstill_speed_m_s) {
      standstill_ = true;
      if (is_fault(reason_)) {
        enter_fault(reason_, true);
      } else if (reason_ == Reason::GoalReached) {
        // Standstill hold on the goal until the driver releases the engage request.
        if (!(in.engage_fresh && in.engage_req == EngageRequest::Engage)) state_ = SupervisorState::Init;
      } else {
        state_ = SupervisorState::Init;  // reason_ kept: reported until the next engage
      }
      return;
    }
    // Time the stop needs at the configured deceleration from the entry speed, plus the margin.
    // Saturated (about 30 years) before the integer cast: a tiny valid deceleration would overflow
    // it (UB); the margin is subtracted from the elapsed time so that a huge margin cannot overflow.
    const S t_stop_s = stop_v0_m_s_ / cfg_.safe_stop_decel_m_s2;
    const std::int64_t t_stop_us = m::us_from_seconds<S>(t_stop_s);
    if (now_us - stop_entry_us_ - cfg_.safe_stop_margin_us > t_stop_us) {
      standstill_ = true;  // assumed: keep holding the brake
      enter_fault(is_fault(reason_) ? reason_ : Reason::SafeStopTimeout, true);
    }
  }

  SupervisorConfig<S> cfg_{};
  bool config_ok_{true};
  SupervisorState state_{SupervisorState::Init};
  Reason reason_{Reason::None};
  bool armed_{false};
  bool entered_tracking_{false};
  bool fault_while_in_control_{false};
  bool standstill_{false};
  S last_speed_m_s_{};
  S stop_v0_m_s_{};
  std::int64_t stop_entry_us_{0};
};

}  // namespace ecu
}  // namespace ztrack
