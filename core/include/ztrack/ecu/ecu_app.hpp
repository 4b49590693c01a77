// The ECU application step: CAN frames in, CAN frames out, pure and allocation-free.
//
// Each period: decode the received frames through the receive checks (length, CRC,
// alive counter, timeout), pair POSE_XY/POSE_HEADING by epoch, run the supervisor,
// feed the controller with the fresh measurement while TRACKING, limit the command
// (saturation, steering slew, jerk) and encode STEERING_CMD, ACCEL_CMD and
// CONTROLLER_STATUS with alive counters and CRCs. A frame that fails a check is never
// used; an input older than its DBC timeout makes the supervisor leave TRACKING in the
// same step (SAFE_STOP), and no NaN or out-of-range value reaches a frame.
//
// Controller: any type with
//   Status start(const Ref& ref, std::int64_t t0_us);
//   Out step(std::int64_t t_us, const Meas& m);   // Out has .cmd{steer_rad, steer_rate_rad_s,
//                                                  // accel_m_s2[, gear]}, .status, .diag.error_m
// Meas: a struct with x_m, y_m, psi_rad, v_m_s, steer_rad (app::Measurement<S>).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/app/gear_interlock.hpp"
#include "ztrack/can/frame.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/can/rx_check.hpp"
#include "ztrack/ecu/actuator_limiter.hpp"
#include "ztrack/ecu/command_encoder.hpp"
#include "ztrack/ecu/dbc_enums.hpp"
#include "ztrack/ecu/ecu_inputs.hpp"
#include "ztrack/ecu/output_judge.hpp"
#include "ztrack/ecu/pose_pairing.hpp"
#include "ztrack/ecu/supervisor.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace ecu {

namespace detail {
/// The controller output's diag.goal_reached (app::ControllerOutput), false for an output without it.
template <class Out>
constexpr auto goal_reached_of(const Out& o, int) -> decltype(bool(o.diag.goal_reached)) {
  return o.diag.goal_reached;
}
/// Fallback of goal_reached_of for outputs without diag.goal_reached.
template <class Out>
constexpr bool goal_reached_of(const Out&, long) {
  return false;
}
/// The controller output's cmd.gear (app::ActuatorCommand), +1 for an output without it.
template <class Out>
constexpr auto gear_of(const Out& o, int) -> decltype(std::int8_t(o.cmd.gear)) {
  return o.cmd.gear;
}
/// Fallback of gear_of for outputs without cmd.gear (forward).
template <class Out>
constexpr std::int8_t gear_of(const Out&, long) {
  return 1;
}
}  // namespace detail

/// The stages of EcuApp::step, in order (for a StageProbe).
enum class EcuStage : std::uint8_t { Begin, Receive, Inputs, Supervise, Control, Limit, Transmit };

/// A probe that ignores the stage marks (the default: no cost).
struct NoStageProbe {
  void mark(EcuStage) {}
};

/// Pose plausibility check: each received pose pair against the one predicted from the previous pair
/// and VEHICLE_STATE (kinematic bicycle about the rear axle: psi' = v tan(delta) / L, position
/// advanced along the mid-interval heading); a larger deviation while TRACKING is POSE_JUMP.
template <class S>
struct PoseCheckConfig {
  S max_position_dev_m{c<S>(0.5)};    ///< |predicted - measured| position above this is a jump (> 0)
  S max_heading_dev_rad{c<S>(0.1)};   ///< |predicted - measured| heading above this is a jump (> 0)
  S wheelbase_m{c<S>(2.5)};           ///< L of the yaw-rate prediction (> 0)
  std::int64_t max_interval_us{100000};///< pairs further apart than this are not compared (re-seed, > 0)
};

/// Longest control period EcuApp accepts (100 ms): beyond it the 50 ms input timeouts would
/// expire between two steps.
constexpr std::int64_t kMaxPeriodUs = 100000;

/// ECU application parameters.
template <class S>
struct EcuConfig {
  std::int64_t period_us{10000};                 ///< control period T (> 0, <= kMaxPeriodUs)
  ActuatorLimits<S> limits{};
  SupervisorConfig<S> supervisor{};
  S tracking_error_limit_m{c<S>(2.0)};           ///< diag.error_m above this is a tracker error
  std::uint16_t max_outside_region_steps{100};   ///< consecutive OutsideProvenRegion steps tolerated
  std::uint8_t max_consecutive_counter_errors{3};///< N of the rx counter check
  std::uint8_t resync_frames{2};                 ///< good counters in a row that revalidate a stream
  std::uint32_t status_every_n_steps{1};         ///< CONTROLLER_STATUS period in steps (>= 1)
  std::int64_t max_step_gap_us{50000};           ///< step-to-step interval above this while TRACKING:
                                                 ///< STEP_DEADLINE_MISSED (> period_us)
  PoseCheckConfig<S> pose_check{};               ///< the pose plausibility check (POSE_JUMP)
};

/// Counters and last values, for logs and tests.
template <class S>
struct EcuDiagnostics {
  std::uint32_t steps{0};
  std::uint32_t rx_frames{0};
  std::uint32_t rx_rejected{0};        ///< failed length/CRC/counter checks
  std::uint32_t rx_decode_errors{0};   ///< passed the checks but a signal was outside its DBC range
  std::uint32_t rx_unknown{0};         ///< ids the ECU does not consume
  std::uint32_t tx_dropped{0};         ///< frames not written for lack of tx capacity
  std::uint32_t encode_saturations{0}; ///< signal encodes that saturated (should stay 0)
  std::uint32_t controller_steps{0};
  Status controller_status{Status::NotReady};
  S tracking_error_m{};
  bool pose_fresh{false};
  bool vehicle_state_fresh{false};
  bool engage_fresh{false};
  LimitedCommand<S> cmd{};
  bool steer_active{false};
  bool accel_active{false};
  bool standstill_req{false};
  std::uint32_t gear_interlocks{0};    ///< ACCEL_CMDs whose gear or acceleration the gear interlock changed
};


/// The ECU application over controller type Controller, reference type Ref and measurement type
/// Meas; Probe (default: none) gets Probe::mark(EcuStage) after each stage of step().
template <class S, class Controller, class Ref, class Meas, class Probe = NoStageProbe>
class EcuApp {
 public:
  using PoseXy = can::gen::PoseXy<S>;

  /// Frames step() writes at most per call.
  static constexpr std::size_t kMaxTxPerStep = 3;

  explicit EcuApp(Controller& controller) : ctl_(controller) {}

  /// Validates and stores the parameters; InvalidArgument leaves the app unconfigured (it reports FAULT
  /// INVALID_CONFIG); NotReady (nothing changed) while in control, whose held command it would reset.
  Status configure(const EcuConfig<S>& cfg) {
    if (sup_.in_control()) {  // TRACKING, SAFE_STOP, and FAULT entered from them (still braking)
      return Status::NotReady;
    }
    configured_ = false;
    const bool ok = cfg.period_us > 0 && cfg.period_us <= kMaxPeriodUs && validate(cfg.limits) &&
                    validate(cfg.supervisor) && m::isfinite(cfg.tracking_error_limit_m) &&
                    cfg.tracking_error_limit_m > S(0) && cfg.status_every_n_steps >= 1 && cfg.resync_frames >= 1 &&
                    cfg.supervisor.safe_stop_decel_m_s2 <= -cfg.limits.min_accel_m_s2 &&
                    cfg.max_step_gap_us > cfg.period_us && valid_pose_check(cfg.pose_check);
    if (!ok) return Status::InvalidArgument;
    cfg_ = cfg;
    limiter_.configure(cfg.limits);
    limiter_.reset(S(0), S(0));
    if (sup_.configure(cfg.supervisor) != Status::Ok) return Status::InvalidArgument;
    rx_.configure(cfg.max_consecutive_counter_errors, cfg.resync_frames);
    judge_.configure(cfg.tracking_error_limit_m, cfg.max_outside_region_steps);
    dt_s_ = m::seconds_from_us<S>(cfg.period_us);
    configured_ = true;
    return Status::Ok;
  }

  /// Loads the trajectory (kept by pointer, must outlive the app); duration_us > 0 ends TRACKING
  /// with TRAJECTORY_COMPLETE that long after engagement, 0 means open-ended.
  Status load_trajectory(const Ref& ref, std::int64_t duration_us) {
    if (duration_us < 0) return Status::InvalidArgument;
    if (sup_.state() == SupervisorState::Tracking || sup_.state() == SupervisorState::SafeStop) {
      return Status::NotReady;  // never swap the reference under a moving vehicle
    }
    ref_ = &ref;
    duration_us_ = duration_us;
    return Status::Ok;
  }

  /// Replaces the trajectory while TRACKING, at the step boundary (the route channel's join,
  /// ecu/route_node.hpp): ref's t = 0 is t0_us, duration_us as load_trajectory's, counted from t0_us;
  /// the controller is restarted on ref at t0_us (Controller::start). The caller makes ref equal to
  /// the current reference from now on up to its join point (ecu/route_plan.hpp). NotReady
  /// (nothing changed) outside TRACKING, InvalidArgument for a negative duration, or the
  /// controller's start() error (nothing changed).
  Status join_trajectory(const Ref& ref, std::int64_t t0_us, std::int64_t duration_us) {
    if (duration_us < 0) return Status::InvalidArgument;
    if (sup_.state() != SupervisorState::Tracking) return Status::NotReady;
    const Status st = ctl_.start(ref, t0_us);
    if (st != Status::Ok) return st;
    ref_ = &ref;
    duration_us_ = duration_us;
    t0_us_ = t0_us;
    return Status::Ok;
  }
  /// The time of the trajectory's t = 0 (engagement or last join) while TRACKING; 0 before the first engagement.
  std::int64_t trajectory_t0_us() const { return t0_us_; }
  /// The loaded trajectory (null before load_trajectory).
  const Ref* trajectory() const { return ref_; }

  /// The platform's CAN controller state: true while bus-off (or down).
  void set_bus_off(bool off) { bus_off_ = off; }
  /// The platform's total count of missed control deadlines (reported, saturating, in the status frame).
  void set_overrun_count(std::uint32_t n) { overruns_ = n; }

  /// Local safe-stop input (docs/protocol.md, "Local stop"), acted on from the next step(): TRACKING
  /// -> SAFE_STOP with this reason (brake at the configured deceleration, steering held), READY -> INIT,
  /// and no engagement while the request is active. LocalStopRequest holds until
  /// clear_safe_stop_request(); Shutdown is never cleared (not even by reset_fault()) and takes
  /// precedence. Any other reason: InvalidArgument and no effect.
  Status request_safe_stop(Reason reason) {
    if (!is_local_stop(reason)) return Status::InvalidArgument;
    if (local_stop_ != Reason::Shutdown) local_stop_ = reason;
    return Status::Ok;
  }
  /// Clears a LocalStopRequest (engaging again needs a fresh ENGAGE edge); NotReady after a Shutdown.
  Status clear_safe_stop_request() {
    if (local_stop_ == Reason::Shutdown) return Status::NotReady;
    local_stop_ = Reason::None;
    return Status::Ok;
  }
  /// The active local stop request: None, LocalStopRequest or Shutdown.
  Reason safe_stop_request() const { return local_stop_; }

  /// One control period at now_us: consumes rx[0..n_rx), writes up to tx_capacity frames to tx,
  /// returns how many were written (STEERING_CMD, ACCEL_CMD, then CONTROLLER_STATUS when due).
  std::size_t step(std::int64_t now_us, const can::Frame* rx, std::size_t n_rx, can::Frame* tx,
                   std::size_t tx_capacity) {
    probe_.mark(EcuStage::Begin);
    m::clear_arith_status<S>();  // Fixed errors of the controller and the limiter are checked in actuate()
    ++diag_.steps;
    receive(now_us, rx, n_rx);
    probe_.mark(EcuStage::Receive);
    const bool step_gap = step_gap_exceeded(now_us);
    const InputsFresh fresh = assess_inputs(now_us);
    probe_.mark(EcuStage::Inputs);
    supervise(now_us, fresh, step_gap);
    probe_.mark(EcuStage::Supervise);
    const Actuation act = actuate(now_us, fresh);
    probe_.mark(EcuStage::Limit);
    const std::size_t n_tx = transmit(act, fresh, tx, tx_capacity);
    probe_.mark(EcuStage::Transmit);
    return n_tx;
  }

  /// Supervisor state after the last step.
  SupervisorState state() const { return sup_.state(); }
  /// Supervisor reason code after the last step.
  Reason reason() const { return sup_.reason(); }
  /// Counters and last values of the application.
  const EcuDiagnostics<S>& diagnostics() const { return diag_; }
  /// Receive-check state of POSE_XY, POSE_HEADING, VEHICLE_STATE and ENGAGE_REQUEST.
  const can::RxChecker& rx_pose_xy() const { return rx_.checker(kRxPoseXy); }
  const can::RxChecker& rx_pose_heading() const { return rx_.checker(kRxPoseHeading); }
  const can::RxChecker& rx_vehicle_state() const { return rx_.checker(kRxVehicleState); }
  const can::RxChecker& rx_engage() const { return rx_.checker(kRxEngageRequest); }
  /// The last fresh measurement handed to the controller.
  const Meas& measurement() const { return meas_; }
  /// Service reset: leaves a latched FAULT for INIT.
  void reset_fault() { sup_.reset(); }
  /// The stage probe (e.g. an instruction counter on the MCU).
  Probe& probe() { return probe_; }

 private:
  /// Freshness of the three inputs after the receive stage.
  struct InputsFresh {
    bool pose{false};
    bool vehicle_state{false};
    bool engage{false};
    bool pose_jump{false};  ///< the latest pose pair failed the plausibility check
  };
  /// The step's command and the flags of its frames.
  struct Actuation {
    LimitedCommand<S> cmd{};
    bool steer_active{false};
    bool accel_active{false};
    bool standstill_req{false};
  };

  /// True if every field of a pose check configuration is finite and positive.
  static bool valid_pose_check(const PoseCheckConfig<S>& p) {
    return m::isfinite(p.max_position_dev_m) && p.max_position_dev_m > S(0) && m::isfinite(p.max_heading_dev_rad) &&
           p.max_heading_dev_rad > S(0) && m::isfinite(p.wheelbase_m) && p.wheelbase_m > S(0) && p.max_interval_us > 0;
  }

  /// True if the gap since the previous step exceeds max_step_gap_us (false on the first step); records now_us.
  bool step_gap_exceeded(std::int64_t now_us) {
    const bool gap = have_last_step_ && (now_us - last_step_us_) > cfg_.max_step_gap_us;
    have_last_step_ = true;
    last_step_us_ = now_us;
    return gap;
  }

  /// Compares the latest pose pair with the one predicted from the previous pair and the vehicle state over
  /// the elapsed time; returns true if it deviates beyond the limits (or is not finite). Cost: one
  /// tan, sin, cos, hypot. Pairs further apart than max_interval_us only re-seed the prediction.
  bool pose_implausible() {
    const std::int64_t t_us = pairing_.paired_us();
    if (!pairing_.has_pair() || (have_prev_pose_ && t_us == prev_pose_us_)) return false;  // no further pair
    const PoseCheckConfig<S>& pc = cfg_.pose_check;
    bool jump = false;
    const std::int64_t dt_us = t_us - prev_pose_us_;
    if (have_prev_pose_ && dt_us >= 0 && dt_us <= pc.max_interval_us) {
      const S dt_s = static_cast<S>(dt_us) * c<S>(1e-6);
      const S v = rx_.values().vehicle.v_m_s;
      const S yaw_rate = v * m::tan(rx_.values().vehicle.steer_rad) / pc.wheelbase_m;
      const S psi_mid = prev_psi_rad_ + c<S>(0.5) * yaw_rate * dt_s;
      const S dx = pairing_.x_m() - (prev_x_m_ + v * m::cos(psi_mid) * dt_s);
      const S dy = pairing_.y_m() - (prev_y_m_ + v * m::sin(psi_mid) * dt_s);
      const S dpsi = m::wrap_pi(pairing_.psi_rad() - (prev_psi_rad_ + yaw_rate * dt_s));
      const S dev_m = m::hypot(dx, dy);
      jump = !(dev_m <= pc.max_position_dev_m) || !(m::abs(dpsi) <= pc.max_heading_dev_rad);
    }
    have_prev_pose_ = true;
    prev_pose_us_ = t_us;
    prev_x_m_ = pairing_.x_m();
    prev_y_m_ = pairing_.y_m();
    prev_psi_rad_ = pairing_.psi_rad();
    return jump;
  }

  /// Stage 1: every received frame through its table row (checks, then decoder).
  void receive(std::int64_t now_us, const can::Frame* rx, std::size_t n_rx) {
    if (rx != nullptr) {
      for (std::size_t i = 0; i < n_rx; ++i) rx_.consume(rx[i], now_us);
    }
    const can::RxCounters& n = rx_.counters();
    diag_.rx_frames = n.frames;
    diag_.rx_rejected = n.rejected;
    diag_.rx_decode_errors = n.decode_errors;
    diag_.rx_unknown = n.unknown;
  }

  /// Stage 2: pose pairing, input freshness, the measurement.
  InputsFresh assess_inputs(std::int64_t now_us) {
    const EcuRxValues<S>& v = rx_.values();
    pairing_.update(rx_.fresh(kRxPoseXy, now_us), v.pose_xy, rx_.received_us(kRxPoseXy),
                    rx_.fresh(kRxPoseHeading, now_us), v.pose_heading, rx_.received_us(kRxPoseHeading));
    InputsFresh f;
    f.pose = pairing_.fresh(now_us, PoseXy::kMsg.rx_timeout_us,
                            rx_pose_xy().stream_valid() && rx_pose_heading().stream_valid());
    f.vehicle_state = rx_.fresh(kRxVehicleState, now_us);
    f.engage = rx_.fresh(kRxEngageRequest, now_us);
    meas_.x_m = pairing_.x_m();
    meas_.y_m = pairing_.y_m();
    meas_.psi_rad = pairing_.psi_rad();
    meas_.v_m_s = v.vehicle.v_m_s;
    meas_.steer_rad = v.vehicle.steer_rad;
    diag_.pose_fresh = f.pose;
    diag_.vehicle_state_fresh = f.vehicle_state;
    diag_.engage_fresh = f.engage;
    f.pose_jump = pose_implausible();
    return f;
  }

  /// Stage 3: the supervisor; a step gap or a pose jump ends TRACKING before the supervisor's own
  /// checks (STEP_DEADLINE_MISSED, then POSE_JUMP); starts the controller on engagement.
  void supervise(std::int64_t now_us, const InputsFresh& fresh, bool step_gap) {
    if (step_gap) sup_.trip(now_us, Reason::StepDeadlineMissed);
    if (fresh.pose_jump) sup_.trip(now_us, Reason::PoseJump);
    SupervisorInputs<S> in;
    in.config_valid = configured_;
    in.trajectory_loaded = ref_ != nullptr;
    in.pose_fresh = fresh.pose;
    in.vehicle_state_fresh = fresh.vehicle_state;
    in.engage_fresh = fresh.engage;
    in.localisation_valid = pairing_.localisation_valid();
    in.bus_off = bus_off_;
    in.engage_req = rx_.values().engage;
    in.local_stop = local_stop_;
    in.v_m_s = meas_.v_m_s;
    in.trajectory_complete = sup_.state() == SupervisorState::Tracking && duration_us_ > 0 &&
                             (now_us - t0_us_) >= duration_us_;
    sup_.step(now_us, in);
    if (sup_.entered_tracking()) {
      t0_us_ = now_us;
      judge_.reset();
      limiter_.reset(meas_.steer_rad, S(0));
      if (ctl_.start(*ref_, now_us) != Status::Ok) sup_.trip(now_us, Reason::TrackerError);
    }
  }

  /// Stages 4-5: the controller while TRACKING, its judgement, and the limited command of the
  /// state (tracking, braking to standstill, or idle following the measured steering).
  Actuation actuate(std::int64_t now_us, const InputsFresh& fresh) {
    Actuation a;
    if (sup_.state() == SupervisorState::Tracking) {
      const auto out = ctl_.step(now_us, meas_);
      probe_.mark(EcuStage::Control);
      ++diag_.controller_steps;
      diag_.controller_status = out.status;
      diag_.tracking_error_m = m::isfinite(out.diag.error_m) ? out.diag.error_m : S(0);
      const Reason r = judge_.judge(out.status, out.cmd.steer_rad, out.cmd.steer_rate_rad_s, out.cmd.accel_m_s2,
                                    out.diag.error_m);
      if (r == Reason::None && detail::goal_reached_of(out, 0)) {
        // Stopped on the goal of a profiled route: the standstill hold below (SAFE_STOP(GOAL_REACHED)).
        sup_.trip(now_us, Reason::GoalReached);
      } else if (r == Reason::None) {
        a.cmd = limiter_.apply(out.cmd.steer_rad, out.cmd.steer_rate_rad_s, out.cmd.accel_m_s2, dt_s_);
        a.cmd.gear = detail::gear_of(out, 0);
        a.steer_active = true;
        a.accel_active = true;
        // A fixed-point error of the controller's step or the limiter (the controller clears the
        // flags at its start; the input stage before it decodes exactly): the command is not used.
        if (m::arith_status<S>() != Status::Ok) sup_.trip(now_us, Reason::CommandNotFinite);
      } else {
        sup_.trip(now_us, r);  // no command is computed from this output
      }
    } else {
      probe_.mark(EcuStage::Control);
    }
    if (sup_.state() == SupervisorState::SafeStop || (sup_.state() == SupervisorState::Fault && sup_.in_control())) {
      // Braking against the measured motion: a reversing vehicle brakes with a > 0, in reverse.
      const bool reversing = meas_.v_m_s < S(0);
      const S d = cfg_.supervisor.safe_stop_decel_m_s2;
      a.cmd = limiter_.apply(limiter_.last_steer_rad(), S(0), reversing ? d : -d, dt_s_);
      a.cmd.gear = reversing ? std::int8_t(-1) : std::int8_t(1);
      a.steer_active = sup_.state() == SupervisorState::SafeStop;
      a.accel_active = true;
      a.standstill_req = sup_.standstill_reached() || sup_.state() == SupervisorState::Fault;
    } else if (!sup_.in_control()) {
      limiter_.reset(fresh.vehicle_state ? meas_.steer_rad : S(0), S(0));
      a.cmd.steer_rad = limiter_.last_steer_rad();
      a.cmd.steer_rate_rad_s = S(0);
      a.cmd.accel_m_s2 = S(0);
    }
    // Output stage, last check (docs/reverse-and-cusps.md): never a gear against the measured
    // motion, never a reverse acceleration while moving forward (nor the converse).
    if (app::gear_interlock<S>(meas_.v_m_s, a.cmd.gear, a.cmd.accel_m_s2)) ++diag_.gear_interlocks;
    diag_.cmd = a.cmd;
    diag_.steer_active = a.steer_active;
    diag_.accel_active = a.accel_active;
    diag_.standstill_req = a.standstill_req;
    return a;
  }

  /// Stage 6: STEERING_CMD, ACCEL_CMD and (when due) CONTROLLER_STATUS into tx.
  std::size_t transmit(const Actuation& a, const InputsFresh& fresh, can::Frame* tx, std::size_t cap) {
    std::size_t n = 0;
    n += emit(enc_.steering(a.cmd, a.steer_active), tx, n, cap);
    n += emit(enc_.accel(a.cmd, a.accel_active, a.standstill_req), tx, n, cap);
    if (++status_step_ >= cfg_.status_every_n_steps || !configured_) {
      status_step_ = 0;
      StatusReport<S> r;
      r.state = configured_ ? sup_.state() : SupervisorState::Fault;
      r.reason = configured_ ? sup_.reason() : Reason::InvalidConfig;
      r.tracking_error_m = diag_.tracking_error_m;
      r.overruns = overruns_;
      r.pose_ok = fresh.pose;
      r.vehicle_state_ok = fresh.vehicle_state;
      r.engage_request_ok = fresh.engage;
      n += emit(enc_.status(r), tx, n, cap);
    }
    diag_.encode_saturations = enc_.saturations();
    return n;
  }

  std::size_t emit(const can::Frame& f, can::Frame* tx, std::size_t n, std::size_t cap) {
    if (tx == nullptr || n >= cap) {
      ++diag_.tx_dropped;
      return 0;
    }
    tx[n] = f;
    return 1;
  }

  Controller& ctl_;
  EcuConfig<S> cfg_{};
  bool configured_{false};
  EcuRxTable<S> rx_{};
  PosePairing<S> pairing_{};
  Supervisor<S> sup_{};
  OutputJudge<S> judge_{};
  ActuatorLimiter<S> limiter_{};
  CommandEncoder<S> enc_{};
  const Ref* ref_{nullptr};
  std::int64_t duration_us_{0};
  std::int64_t t0_us_{0};
  S dt_s_{c<S>(0.01)};
  Meas meas_{};
  Reason local_stop_{Reason::None};
  bool bus_off_{false};
  std::uint32_t overruns_{0};
  std::uint32_t status_step_{0};
  bool have_last_step_{false};
  std::int64_t last_step_us_{0};
  bool have_prev_pose_{false};
  std::int64_t prev_pose_us_{0};
  S prev_x_m_{};
  S prev_y_m_{};
  S prev_psi_rad_{};
  EcuDiagnostics<S> diag_{};
  Probe probe_{};
};

}  // namespace ecu
}  // namespace ztrack
