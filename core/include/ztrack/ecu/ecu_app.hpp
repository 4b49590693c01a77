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
//                                                  // accel_m_s2}, .status, .diag.error_m
// Meas: a struct with x_m, y_m, psi_rad, v_m_s, steer_rad (app::Measurement<S>).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/can/rx_check.hpp"
#include "ztrack/can/signal.hpp"
#include "ztrack/ecu/actuator_limiter.hpp"
#include "ztrack/ecu/supervisor.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace ecu {

namespace detail {
/// True if every SupervisorState, Reason and EngageRequest value equals the DBC value table entry.
constexpr bool enums_match_dbc() {
  using SV = can::gen::SupervisorStateValue;
  using FC = can::gen::FaultCodeValue;
  using EV = can::gen::EngageReqValue;
  const SupervisorState st[] = {SupervisorState::Init, SupervisorState::Ready, SupervisorState::Tracking,
                                SupervisorState::SafeStop, SupervisorState::Fault};
  const SV sv[] = {SV::kInit, SV::kReady, SV::kTracking, SV::kSafeStop, SV::kFault};
  for (int i = 0; i < 5; ++i) {
    if (static_cast<int>(st[i]) != static_cast<int>(sv[i])) return false;
  }
  const Reason rs[] = {Reason::None, Reason::DisengageRequest, Reason::PoseTimeout, Reason::VehicleStateTimeout,
                       Reason::EngageRequestTimeout, Reason::LocalisationInvalid, Reason::TrackerError,
                       Reason::CommandNotFinite, Reason::BusOff, Reason::SafeStopTimeout, Reason::InvalidConfig,
                       Reason::TrajectoryComplete, Reason::EngageRequestInvalid, Reason::LocalStopRequest,
                       Reason::Shutdown};
  const FC fc[] = {FC::kNone, FC::kDisengageRequest, FC::kPoseTimeout, FC::kVehicleStateTimeout,
                   FC::kEngageRequestTimeout, FC::kLocalisationInvalid, FC::kTrackerError, FC::kCommandNotFinite,
                   FC::kBusOff, FC::kSafeStopTimeout, FC::kInvalidConfig, FC::kTrajectoryComplete,
                   FC::kEngageRequestInvalid, FC::kLocalStopRequest, FC::kShutdown};
  for (int i = 0; i < 15; ++i) {
    if (static_cast<int>(rs[i]) != static_cast<int>(fc[i])) return false;
  }
  const EngageRequest er[] = {EngageRequest::None, EngageRequest::Engage, EngageRequest::Disengage,
                              EngageRequest::Invalid};
  const EV ev[] = {EV::kNone, EV::kEngage, EV::kDisengage, EV::kInvalid};
  for (int i = 0; i < 4; ++i) {
    if (static_cast<int>(er[i]) != static_cast<int>(ev[i])) return false;
  }
  return true;
}
static_assert(enums_match_dbc(), "supervisor enums must match the DBC value tables");
}  // namespace detail

/// ECU application parameters.
template <class S>
struct EcuConfig {
  std::int64_t period_us{10000};                 ///< control period T (> 0, <= 100 ms)
  ActuatorLimits<S> limits{};
  SupervisorConfig<S> supervisor{};
  S tracking_error_limit_m{c<S>(2.0)};           ///< diag.error_m above this is a tracker error
  std::uint16_t max_outside_region_steps{100};   ///< consecutive OutsideProvenRegion steps tolerated
  std::uint8_t max_consecutive_counter_errors{3};///< N of the rx counter check
  std::uint8_t resync_frames{2};                 ///< good counters in a row that revalidate a stream
  std::uint32_t status_every_n_steps{1};         ///< CONTROLLER_STATUS period in steps (>= 1)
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
};

/// The ECU application over controller type Controller, reference type Ref and measurement type Meas.
template <class S, class Controller, class Ref, class Meas>
class EcuApp {
 public:
  using StCmd = can::gen::SteeringCmd<S>;
  using AcCmd = can::gen::AccelCmd<S>;
  using CtlStatus = can::gen::ControllerStatus<S>;
  using PoseXy = can::gen::PoseXy<S>;
  using PoseHd = can::gen::PoseHeading<S>;
  using VehState = can::gen::VehicleState<S>;
  using Engage = can::gen::EngageRequest<S>;

  /// Frames step() writes at most per call.
  static constexpr std::size_t kMaxTxPerStep = 3;

  explicit EcuApp(Controller& controller) : ctl_(controller) {}

  /// Validates and stores the parameters; InvalidArgument leaves the app unconfigured (it reports FAULT
  /// INVALID_CONFIG); NotReady (nothing changed) in TRACKING or SAFE_STOP, whose held command it would reset.
  Status configure(const EcuConfig<S>& cfg) {
    if (sup_.state() == SupervisorState::Tracking || sup_.state() == SupervisorState::SafeStop) {
      return Status::NotReady;
    }
    configured_ = false;
    const bool ok = cfg.period_us > 0 && cfg.period_us <= 100000 && validate(cfg.limits) &&
                    validate(cfg.supervisor) && m::isfinite(cfg.tracking_error_limit_m) &&
                    cfg.tracking_error_limit_m > S(0) && cfg.status_every_n_steps >= 1 && cfg.resync_frames >= 1 &&
                    cfg.supervisor.safe_stop_decel_m_s2 <= -cfg.limits.min_accel_m_s2;
    if (!ok) return Status::InvalidArgument;
    cfg_ = cfg;
    limiter_.configure(cfg.limits);
    limiter_.reset(S(0), S(0));
    if (sup_.configure(cfg.supervisor) != Status::Ok) return Status::InvalidArgument;
    const std::uint8_t n = cfg.max_consecutive_counter_errors;
    const std::uint8_t r = cfg.resync_frames;
    rx_pose_xy_ = can::RxChecker(can::rx_config_for(PoseXy::kMsg, n, r));
    rx_pose_hd_ = can::RxChecker(can::rx_config_for(PoseHd::kMsg, n, r));
    rx_vehicle_ = can::RxChecker(can::rx_config_for(VehState::kMsg, n, r));
    rx_engage_ = can::RxChecker(can::rx_config_for(Engage::kMsg, n, r));
    dt_s_ = static_cast<S>(cfg.period_us) * c<S>(1e-6);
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
    ++diag_.steps;
    if (rx != nullptr) {
      for (std::size_t i = 0; i < n_rx; ++i) consume(rx[i], now_us);
    }
    // Pose: a matched XY/heading pair, both accepted, decoded and fresh; the pair is as old as
    // its older frame (not the time it was looked at, which would stretch the timeout).
    if (good_xy_.fresh(rx_pose_xy_, now_us) && good_hd_.fresh(rx_pose_hd_, now_us) && xy_epoch_ == hd_epoch_) {
      meas_.x_m = xy_x_;
      meas_.y_m = xy_y_;
      meas_.psi_rad = hd_psi_;
      loc_valid_ = hd_valid_;
      last_pair_us_ = good_xy_.t_us < good_hd_.t_us ? good_xy_.t_us : good_hd_.t_us;
      have_pair_ = true;
    }
    const bool pose_fresh = have_pair_ && now_us >= last_pair_us_ &&
                            (now_us - last_pair_us_) <= PoseXy::kMsg.rx_timeout_us && rx_pose_xy_.stream_valid() &&
                            rx_pose_hd_.stream_valid();
    const bool vs_fresh = good_vs_.fresh(rx_vehicle_, now_us);
    const bool en_fresh = good_en_.fresh(rx_engage_, now_us);
    diag_.pose_fresh = pose_fresh;
    diag_.vehicle_state_fresh = vs_fresh;
    diag_.engage_fresh = en_fresh;

    SupervisorInputs<S> in;
    in.config_valid = configured_;
    in.trajectory_loaded = ref_ != nullptr;
    in.pose_fresh = pose_fresh;
    in.vehicle_state_fresh = vs_fresh;
    in.engage_fresh = en_fresh;
    in.localisation_valid = loc_valid_;
    in.bus_off = bus_off_;
    in.engage_req = engage_req_;
    in.local_stop = local_stop_;
    in.v_m_s = meas_.v_m_s;
    in.trajectory_complete = sup_.state() == SupervisorState::Tracking && duration_us_ > 0 &&
                             (now_us - t0_us_) >= duration_us_;
    sup_.step(now_us, in);

    if (sup_.entered_tracking()) {
      t0_us_ = now_us;
      outside_steps_ = 0;
      limiter_.reset(meas_.steer_rad, S(0));
      if (ctl_.start(*ref_, now_us) != Status::Ok) sup_.trip(now_us, Reason::TrackerError);
    }

    LimitedCommand<S> cmd{};
    bool steer_active = false;
    bool accel_active = false;
    bool standstill_req = false;
    if (sup_.state() == SupervisorState::Tracking) {
      const auto out = ctl_.step(now_us, meas_);
      ++diag_.controller_steps;
      diag_.controller_status = out.status;
      diag_.tracking_error_m = m::isfinite(out.diag.error_m) ? out.diag.error_m : S(0);
      const Reason r = judge(out.status, out.cmd.steer_rad, out.cmd.steer_rate_rad_s, out.cmd.accel_m_s2,
                             out.diag.error_m);
      if (r == Reason::None) {
        cmd = limiter_.apply(out.cmd.steer_rad, out.cmd.steer_rate_rad_s, out.cmd.accel_m_s2, dt_s_);
        steer_active = true;
        accel_active = true;
      } else {
        sup_.trip(now_us, r);  // no command is computed from this output
      }
    }
    if (sup_.state() == SupervisorState::SafeStop || (sup_.state() == SupervisorState::Fault && sup_.in_control())) {
      const S hold = limiter_.last_steer_rad();
      cmd = limiter_.apply(hold, S(0), -cfg_.supervisor.safe_stop_decel_m_s2, dt_s_);
      steer_active = sup_.state() == SupervisorState::SafeStop;
      accel_active = true;
      standstill_req = sup_.standstill_reached() || sup_.state() == SupervisorState::Fault;
    } else if (!sup_.in_control()) {
      limiter_.reset(vs_fresh ? meas_.steer_rad : S(0), S(0));
      cmd.steer_rad = limiter_.last_steer_rad();
      cmd.steer_rate_rad_s = S(0);
      cmd.accel_m_s2 = S(0);
    }
    diag_.cmd = cmd;
    diag_.steer_active = steer_active;
    diag_.accel_active = accel_active;
    diag_.standstill_req = standstill_req;

    std::size_t n_tx = 0;
    can::Frame f = encode_steering(cmd, steer_active);
    n_tx += emit(f, tx, n_tx, tx_capacity);
    f = encode_accel(cmd, accel_active, standstill_req);
    n_tx += emit(f, tx, n_tx, tx_capacity);
    if (++status_step_ >= cfg_.status_every_n_steps || !configured_) {
      status_step_ = 0;
      f = encode_status(pose_fresh, vs_fresh, en_fresh);
      n_tx += emit(f, tx, n_tx, tx_capacity);
    }
    return n_tx;
  }

  /// Supervisor state after the last step.
  SupervisorState state() const { return sup_.state(); }
  /// Supervisor reason code after the last step.
  Reason reason() const { return sup_.reason(); }
  /// Counters and last values of the application.
  const EcuDiagnostics<S>& diagnostics() const { return diag_; }
  /// Receive-check state of POSE_XY, POSE_HEADING, VEHICLE_STATE and ENGAGE_REQUEST.
  const can::RxChecker& rx_pose_xy() const { return rx_pose_xy_; }
  const can::RxChecker& rx_pose_heading() const { return rx_pose_hd_; }
  const can::RxChecker& rx_vehicle_state() const { return rx_vehicle_; }
  const can::RxChecker& rx_engage() const { return rx_engage_; }
  /// The last fresh measurement handed to the controller.
  const Meas& measurement() const { return meas_; }
  /// Service reset: leaves a latched FAULT for INIT.
  void reset_fault() { sup_.reset(); }

 private:
  /// Time of the last frame of one input that passed the checks AND decoded inside its DBC
  /// ranges: a checked but undecodable frame must not keep the input fresh.
  struct GoodData {
    bool have{false};
    std::int64_t t_us{0};
    void mark(std::int64_t now_us) {
      have = true;
      t_us = now_us;
    }
    bool fresh(const can::RxChecker& chk, std::int64_t now_us) const {
      return have && chk.stream_valid() && now_us >= t_us && (now_us - t_us) <= chk.config().timeout_us;
    }
  };

  /// Reason to stop tracking because of this controller output (None: usable).
  Reason judge(Status st, S steer, S rate, S accel, S error_m) {
    if (!(m::isfinite(steer) && m::isfinite(rate) && m::isfinite(accel))) return Reason::CommandNotFinite;
    if (st == Status::OutsideProvenRegion) {
      if (++outside_steps_ > cfg_.max_outside_region_steps) return Reason::TrackerError;
    } else {
      outside_steps_ = 0;
      if (st != Status::Ok && st != Status::SpeedTooLowForSteering) return Reason::TrackerError;
    }
    if (!m::isfinite(error_m) || error_m > cfg_.tracking_error_limit_m) return Reason::TrackerError;
    return Reason::None;
  }

  void consume(const can::Frame& f, std::int64_t now_us) {
    ++diag_.rx_frames;
    if (f.extended) {
      ++diag_.rx_unknown;
      return;
    }
    switch (f.id) {
      case PoseXy::kMsg.id: {
        if (!accept(rx_pose_xy_, f, now_us)) return;
        const auto x = can::decode(PoseXy::kPoseX, f.data);
        const auto y = can::decode(PoseXy::kPoseY, f.data);
        const auto e = can::decode_raw(PoseXy::kPoseEpoch, f.data);
        if (!x.ok() || !y.ok() || !e.ok()) { ++diag_.rx_decode_errors; return; }
        xy_x_ = x.value;
        xy_y_ = y.value;
        xy_epoch_ = e.value;
        good_xy_.mark(now_us);
        return;
      }
      case PoseHd::kMsg.id: {
        if (!accept(rx_pose_hd_, f, now_us)) return;
        const auto h = can::decode(PoseHd::kPoseHeading, f.data);
        const auto e = can::decode_raw(PoseHd::kPoseEpoch, f.data);
        const auto v = can::decode_raw(PoseHd::kPoseValid, f.data);
        if (!h.ok() || !e.ok() || !v.ok()) { ++diag_.rx_decode_errors; return; }
        hd_psi_ = h.value;
        hd_epoch_ = e.value;
        hd_valid_ = v.value == static_cast<std::int64_t>(can::gen::PoseValidValue::kValid);
        good_hd_.mark(now_us);
        return;
      }
      case VehState::kMsg.id: {
        if (!accept(rx_vehicle_, f, now_us)) return;
        const auto v = can::decode(VehState::kVehicleSpeed, f.data);
        const auto d = can::decode(VehState::kSteerAngle, f.data);
        if (!v.ok() || !d.ok()) { ++diag_.rx_decode_errors; return; }
        meas_.v_m_s = v.value;
        meas_.steer_rad = d.value;
        good_vs_.mark(now_us);
        return;
      }
      case Engage::kMsg.id: {
        if (!accept(rx_engage_, f, now_us)) return;
        const auto r = can::decode_raw(Engage::kEngageReq, f.data);
        if (!r.ok()) { ++diag_.rx_decode_errors; return; }
        engage_req_ = static_cast<EngageRequest>(r.value);
        good_en_.mark(now_us);
        return;
      }
      default: ++diag_.rx_unknown; return;
    }
  }

  bool accept(can::RxChecker& chk, const can::Frame& f, std::int64_t now_us) {
    if (chk.check(f, now_us) == can::RxVerdict::Accepted) return true;
    ++diag_.rx_rejected;
    return false;
  }

  void count(Status s) {
    if (s != Status::Ok) ++diag_.encode_saturations;
  }

  can::Frame encode_steering(const LimitedCommand<S>& c, bool active) {
    can::Frame f = can::blank_frame(StCmd::kMsg);
    count(can::encode_raw(StCmd::kSteerReqActive, active ? 1 : 0, f.data));
    count(can::encode(StCmd::kSteerAngleCmd, c.steer_rad, f.data));
    count(can::encode(StCmd::kSteerRateCmd, c.steer_rate_rad_s, f.data));
    can::seal(f, ctr_steer_);
    ctr_steer_ = can::next_counter(ctr_steer_);
    return f;
  }

  can::Frame encode_accel(const LimitedCommand<S>& c, bool active, bool standstill) {
    can::Frame f = can::blank_frame(AcCmd::kMsg);
    count(can::encode_raw(AcCmd::kAccelReqActive, active ? 1 : 0, f.data));
    count(can::encode_raw(AcCmd::kStandstillReq, standstill ? 1 : 0, f.data));
    count(can::encode(AcCmd::kAccelReq, c.accel_m_s2, f.data));
    can::seal(f, ctr_accel_);
    ctr_accel_ = can::next_counter(ctr_accel_);
    return f;
  }

  can::Frame encode_status(bool pose_ok, bool vs_ok, bool en_ok) {
    can::Frame f = can::blank_frame(CtlStatus::kMsg);
    const SupervisorState st = configured_ ? sup_.state() : SupervisorState::Fault;
    const Reason rs = configured_ ? sup_.reason() : Reason::InvalidConfig;
    count(can::encode_raw(CtlStatus::kSupervisorState, static_cast<std::int64_t>(st), f.data));
    count(can::encode_raw(CtlStatus::kFaultCode, static_cast<std::int64_t>(rs), f.data));
    // Saturation at 65.535 m is the documented behaviour of TRACKING_ERROR, not counted.
    can::encode(CtlStatus::kTrackingError, m::clamp(diag_.tracking_error_m, S(0), CtlStatus::kTrackingError.max),
                f.data);
    can::encode_raw(CtlStatus::kOverrunCount, static_cast<std::int64_t>(overruns_), f.data);
    count(can::encode_raw(CtlStatus::kPoseOk, pose_ok ? 1 : 0, f.data));
    count(can::encode_raw(CtlStatus::kVehicleStateOk, vs_ok ? 1 : 0, f.data));
    count(can::encode_raw(CtlStatus::kEngageRequestOk, en_ok ? 1 : 0, f.data));
    can::seal(f, ctr_status_);
    ctr_status_ = can::next_counter(ctr_status_);
    return f;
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
  Supervisor<S> sup_{};
  ActuatorLimiter<S> limiter_{};
  can::RxChecker rx_pose_xy_{};
  can::RxChecker rx_pose_hd_{};
  can::RxChecker rx_vehicle_{};
  can::RxChecker rx_engage_{};
  const Ref* ref_{nullptr};
  std::int64_t duration_us_{0};
  std::int64_t t0_us_{0};
  S dt_s_{c<S>(0.01)};
  Meas meas_{};
  S xy_x_{};
  S xy_y_{};
  S hd_psi_{};
  GoodData good_xy_{};
  GoodData good_hd_{};
  GoodData good_vs_{};
  GoodData good_en_{};
  std::int64_t xy_epoch_{-1};
  std::int64_t hd_epoch_{-2};
  bool hd_valid_{false};
  bool loc_valid_{false};
  bool have_pair_{false};
  std::int64_t last_pair_us_{0};
  EngageRequest engage_req_{EngageRequest::None};
  Reason local_stop_{Reason::None};
  bool bus_off_{false};
  std::uint32_t overruns_{0};
  std::uint16_t outside_steps_{0};
  std::uint32_t status_step_{0};
  std::uint8_t ctr_steer_{0};
  std::uint8_t ctr_accel_{0};
  std::uint8_t ctr_status_{0};
  EcuDiagnostics<S> diag_{};
};

}  // namespace ecu
}  // namespace ztrack
