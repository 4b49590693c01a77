// The ECU's route channel (docs/routes.md, docs/protocol.md "Routes on the ECU"): route
// messages in (the core ISO-TP receiver on ROUTE_REQUEST answering flow control on
// ROUTE_FLOW_CONTROL, or whole messages from the platform's own ISO-TP stack), the SecOC check
// (route::verify_route with the authenticator Auth and the persisted freshness in Store),
// planning into the SECOND trajectory buffer outside the control step, the swap at a step
// boundary, and ROUTE_STATUS: an answer for every route message, and every status_period_us
// the last answer, the active route id and the progress along it.
//
// Two contexts (they may be two threads, or the control interrupt and the MCU idle loop):
//  * control context, once per control period around EcuApp::step:
//      begin_step(ecu, now)  the swap of a finished planning (load_trajectory in INIT/READY/FAULT,
//                            join_trajectory while TRACKING), and its answer queued;
//      on_frame / poll       the ISO-TP receiver (or submit(msg, len) with a whole message);
//      end_step(ecu, now)    the snapshot a submission uses (state, pose, reference time) and
//                            the engage-from-anywhere re-plan trigger;
//      transmit(now, tx, n)  flow control, answers, the periodic ROUTE_STATUS (the progress:
//                            one trajectory sample, only in a step that sends a status frame).
//    None of these verifies, plans or stores: their cost is O(message length) at most (a copy).
//  * planning context, lower priority: plan_pending() does the CMAC check, the planning
//    (RoutePlanner) into the spare buffer and the freshness store, then hands the result to
//    the control context. Cost: one CMAC over the message (about 17 AES blocks for 16
//    waypoints), one planner query per leg, the trajectory build, one Store::store.
// One job at a time: a route message that arrives while one is being planned (or waits for
// its swap) is answered BUSY and changes nothing; a rejected route changes nothing; a route is
// applied whole at one step boundary or not at all. The two contexts share one atomic job
// state (release/acquire): the control context writes the job only while it is Idle, the
// planning context only while it is Submitted, the control context reads the result once Done.
//
// Auth: any type with verify(slot, parts, n_parts, tag, tag_len) const -> Status (as
// hal::MessageAuthenticator). Store: load(std::uint64_t&) const -> Status and
// store(std::uint64_t) -> Status (as hal::CounterStore). App: EcuApp over Traj.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "ztrack/can/frame.hpp"
#include "ztrack/can/messages.hpp"
#include "ztrack/can/signal.hpp"
#include "ztrack/ecu/route_plan.hpp"
#include "ztrack/ecu/supervisor.hpp"
#include "ztrack/isotp/isotp_rx.hpp"
#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/route/bytes.hpp"
#include "ztrack/route/route_codec.hpp"
#include "ztrack/route/route_result.hpp"
#include "ztrack/status.hpp"

namespace ztrack {
namespace ecu {

/// CAN ids of the route channel (docs/protocol.md "Routes").
constexpr std::uint32_t kRouteRequestId = 0x6A0;
constexpr std::uint32_t kRouteFlowControlId = 0x6A8;
/// ISO-TP receive buffer of the ECU: larger than the 258-byte maximum so that a 17-waypoint
/// route arrives and is answered TOO_MANY_WAYPOINTS rather than overflowing.
constexpr std::size_t kRouteRxCapacity = 512;

/// Parameters of the route channel.
template <class S>
struct RouteNodeConfig {
  RoutePlanConfig<S> plan{};
  isotp::RxConfig isotp{kRouteRequestId, kRouteFlowControlId, false, 0, 0, 1000000, true, 0xCC};
  route::SecOcParams secoc{0, static_cast<std::uint16_t>(kRouteRequestId)};
  std::int64_t status_period_us{100000};  ///< periodic ROUTE_STATUS (> 0)
};

/// What the route channel counted (control context), for logs and tests.
struct RouteNodeStatistics {
  std::uint32_t messages{0};          ///< complete route messages handed in (ISO-TP or platform)
  std::uint32_t accepted{0};          ///< routes applied (swapped in)
  std::uint32_t rejected{0};          ///< answers other than ACCEPTED (BUSY and TRANSPORT_ERROR included)
  std::uint32_t transport_errors{0};  ///< ISO-TP receptions abandoned
  std::uint32_t approaches{0};        ///< engage-from-anywhere re-plans applied
  std::uint32_t answers_dropped{0};   ///< answers lost for a full queue (should stay 0)
  std::uint32_t status_frames{0};     ///< ROUTE_STATUS frames written
  std::uint32_t answers{0};           ///< of which answers to a message (the rest are periodic)
};

template <class S, class Traj, class Auth, class Store, std::size_t RxCapacity = kRouteRxCapacity>
class RouteNode {
 public:
  /// Answers queued at most between two transmit() calls.
  static constexpr std::size_t kAnswerQueue = 4;
  /// Frames transmit() writes at most per call: a flow control, the answers, the periodic status.
  static constexpr std::size_t kMaxTxPerStep = 1 + kAnswerQueue + 1;

  /// Stores the parameters, the authenticator and the freshness store (both kept by pointer) and
  /// loads the last accepted freshness; a store that cannot be read (NotReady: never provisioned,
  /// CorruptInput) or holds a value beyond 32 bits leaves security_available() false: every
  /// authentic route is then SECURITY_UNAVAILABLE (fail closed). Ok, or InvalidArgument
  /// (unconfigured) for a bad plan, ISO-TP or period parameter.
  Status configure(const RouteNodeConfig<S>& c, const Auth& auth, Store& store) {
    configured_ = false;
    if (c.status_period_us <= 0 || planner_.configure(c.plan) != Status::Ok || rx_.configure(c.isotp) != Status::Ok) {
      return Status::InvalidArgument;
    }
    cfg_ = c;
    auth_ = &auth;
    store_ = &store;
    std::uint64_t v = 0;
    security_ok_ = store.load(v) == Status::Ok && v <= 0xFFFFFFFFULL;
    last_freshness_ = security_ok_ ? static_cast<std::uint32_t>(v) : 0U;
    job_.store(kIdle, std::memory_order_release);
    configured_ = true;
    return Status::Ok;
  }

  /// The route driven before any route arrives (the configuration file's; may be null): it is
  /// active with route id 0 and is never written. Call before the first step.
  void adopt(const Traj* start_up) {
    active_ = start_up;
    active_id_ = 0;
    active_len_m_ = start_up != nullptr ? start_up->length_m() : S(0);
    route_start_s_m_ = S(0);
    spare_ = 0;
  }

  // ---- control context ----

  /// At the step boundary before EcuApp::step: applies a finished planning (TRACKING: join
  /// when still TRACKING on the same engagement and before the join point; otherwise load when
  /// neither TRACKING nor SAFE_STOP) and queues its answer; a result that no longer fits the
  /// state is answered BUSY and dropped. O(1).
  template <class App>
  void begin_step(App& ecu, std::int64_t now_us) {
    if (!configured_ || job_.load(std::memory_order_acquire) != kDone) return;
    route::RouteResult r = job_result_;
    if (job_kind_ == JobKind::Message && job_freshness_advanced_) last_freshness_ = job_freshness_;
    if (r == route::RouteResult::Accepted) r = apply(ecu, now_us);
    if (job_kind_ == JobKind::Message) {
      answer(r, job_route_id_);
    }
    job_.store(kIdle, std::memory_order_release);
  }

  /// Feeds a received frame to the ISO-TP receiver; false if it is not on ROUTE_REQUEST. A
  /// complete message is submitted, an abandoned reception answered TRANSPORT_ERROR. O(8), O(len) on completion.
  bool on_frame(const can::Frame& f, std::int64_t now_us) {
    if (!configured_ || !rx_.on_frame(f, now_us)) return false;
    take_transport_error();
    if (rx_.has_message()) {
      submit(rx_.message(), rx_.message_size(), now_us);
      rx_.release();
    }
    return true;
  }

  /// N_Cr supervision of the ISO-TP receiver (a sender silent mid-message: TRANSPORT_ERROR). O(1).
  void poll(std::int64_t now_us) {
    if (!configured_) return;
    rx_.poll(now_us);
    take_transport_error();
  }

  /// A whole route message (from the core receiver, or the platform's ISO-TP socket) at now_us:
  /// BUSY while a job is pending or in SAFE_STOP (nothing changes); otherwise copied for the
  /// planning context with the snapshot of the last end_step(). O(len).
  void submit(const std::uint8_t* msg, std::size_t len, std::int64_t now_us) {
    if (!configured_) return;
    ++stats_.messages;
    const std::uint16_t id = (msg != nullptr && len >= 4) ? route::get_u16_le(msg + route::offset::kRouteId) : 0;
    if (job_.load(std::memory_order_acquire) != kIdle || obs_.state == SupervisorState::SafeStop) {
      answer(route::RouteResult::Busy, id);
      return;
    }
    if (msg == nullptr || len > RxCapacity) {
      answer(msg == nullptr ? route::RouteResult::BadLength : route::RouteResult::TransportError, id);
      return;
    }
    for (std::size_t i = 0; i < len; ++i) job_msg_[i] = msg[i];
    job_len_ = len;
    job_route_id_ = id;
    job_last_freshness_ = last_freshness_;
    post(JobKind::Message, now_us);
  }

  /// The platform's ISO-TP stack abandoned a reception (sequence error, timeout, overflow): TRANSPORT_ERROR.
  void report_transport_error() {
    ++stats_.transport_errors;
    answer(route::RouteResult::TransportError, 0);
  }

  /// After EcuApp::step: the snapshot for the next submission (state, pose, reference time),
  /// and engage from anywhere (INIT/READY, a route from the bus, the pose fresh and off the
  /// route's start and off the last attempt: a re-plan from the pose is submitted). O(1).
  template <class App>
  void end_step(const App& ecu, std::int64_t now_us) {
    if (!configured_) return;
    obs_.state = ecu.state();
    obs_.pose_fresh = ecu.diagnostics().pose_fresh;
    obs_.pose = Pose2<S>{ecu.measurement().x_m, ecu.measurement().y_m, ecu.measurement().psi_rad};
    obs_.t0_us = ecu.trajectory_t0_us();
    const bool idle_state = obs_.state == SupervisorState::Init || obs_.state == SupervisorState::Ready;
    const bool pose_finite = m::isfinite(obs_.pose.x_m) && m::isfinite(obs_.pose.y_m) && m::isfinite(obs_.pose.psi_rad);
    if (cfg_.plan.engage_from_anywhere && idle_state && obs_.pose_fresh && pose_finite && active_id_ != 0 &&
        job_.load(std::memory_order_acquire) == kIdle && !planner_.on_pose(obs_.pose, active_start_) &&
        !(have_attempt_ && planner_.on_pose(obs_.pose, attempt_pose_))) {
      have_attempt_ = true;
      attempt_pose_ = obs_.pose;
      job_raw_ = active_raw_;
      post(JobKind::Approach, now_us);
    }
  }

  /// Writes the pending flow control, the queued answers and (every status_period_us) the
  /// periodic ROUTE_STATUS into tx[0..cap); returns how many. O(frames).
  std::size_t transmit(std::int64_t now_us, can::Frame* tx, std::size_t cap) {
    if (!configured_ || tx == nullptr) return 0;
    const bool status_due = n_answers_ > 0 || !have_periodic_ || now_us >= periodic_due_us_;
    if (status_due) update_progress(now_us);  // sampled only when a ROUTE_STATUS goes out
    std::size_t n = 0;
    can::Frame fc;
    if (n < cap && rx_.take_flow_control(fc)) tx[n++] = fc;
    while (n < cap && n_answers_ > 0) {
      const Answer& a = answers_[0];
      last_result_ = a.result;
      last_id_ = a.route_id;
      tx[n++] = status_frame();
      ++stats_.answers;
      for (std::size_t i = 1; i < n_answers_; ++i) answers_[i - 1] = answers_[i];
      --n_answers_;
      periodic_due_us_ = now_us + cfg_.status_period_us;
    }
    if (n < cap && (!have_periodic_ || now_us >= periodic_due_us_)) {
      have_periodic_ = true;
      periodic_due_us_ = now_us + cfg_.status_period_us;
      tx[n++] = status_frame();
    }
    return n;
  }

  // ---- planning context ----

  /// Processes the submitted job, if any: the secured check (verify_route: length, version,
  /// CRC-32, count, CMAC, freshness, ranges), the planning into the spare buffer (a join while
  /// TRACKING, else the route with engage from anywhere) and, for an accepted message, the
  /// freshness store (a failing store: SECURITY_UNAVAILABLE, not applied). True if it did a job.
  /// Cost: see the file comment (the one expensive call of the channel; never in the step).
  bool plan_pending() {
    if (!configured_ || job_.load(std::memory_order_acquire) != kSubmitted) return false;
    job_freshness_advanced_ = false;
    route::RouteResult r = route::RouteResult::Accepted;
    if (job_kind_ == JobKind::Message) {
      std::uint32_t fv = 0;
      r = route::verify_route(job_msg_, job_len_, *auth_, cfg_.secoc, job_last_freshness_, job_raw_, fv);
      if (!security_ok_ && (r == route::RouteResult::Accepted || r == route::RouteResult::Replayed)) {
        r = route::RouteResult::SecurityUnavailable;
      }
      job_freshness_ = fv;
    }
    if (r == route::RouteResult::Accepted) {
      Traj& out = bufs_[spare_];
      if (job_tracking_ && job_ref_ != nullptr) {
        r = planner_.plan_join(*job_ref_, job_t_cut_s_, job_raw_, out, job_plan_);
      } else {
        r = planner_.plan(job_raw_, job_pose_fresh_ ? &job_pose_ : nullptr, out, job_plan_);
      }
    }
    if (r == route::RouteResult::Accepted && job_kind_ == JobKind::Message) {
      if (store_->store(job_freshness_) != Status::Ok) {
        r = route::RouteResult::SecurityUnavailable;
      } else {
        job_freshness_advanced_ = true;
      }
    }
    job_result_ = r;
    job_.store(kDone, std::memory_order_release);
    return true;
  }

  /// True while a job waits for plan_pending() (the platform's wake-up test).
  bool work_pending() const { return job_.load(std::memory_order_acquire) == kSubmitted; }

  // ---- introspection (control context) ----

  /// The trajectory being driven (the adopted one until a route is applied), or null.
  const Traj* active() const { return active_; }
  /// Route id of the active route (0: the adopted one, or none).
  std::uint16_t active_route_id() const { return active_id_; }
  /// The active route as received (meaningful once active_route_id() != 0).
  const route::RouteRaw& active_route() const { return active_raw_; }
  /// The planning facts of the active route (approach, join point, where the route begins).
  const PlannedRoute<S>& active_plan() const { return active_plan_; }
  /// Progress along the active route last reported on ROUTE_STATUS, 0.5 % per count (0 .. 200).
  std::uint8_t progress_raw() const { return progress_raw_; }
  /// Result and route id of the last answer sent.
  route::RouteResult last_result() const { return last_result_; }
  std::uint16_t last_route_id() const { return last_id_; }
  /// The last accepted freshness value (route counter).
  std::uint32_t last_freshness() const { return last_freshness_; }
  /// False if the freshness store could not be read at configure() (routes then fail closed).
  bool security_available() const { return security_ok_; }
  /// Counters since construction.
  const RouteNodeStatistics& statistics() const { return stats_; }
  /// The ISO-TP receiver's own counters.
  const isotp::RxStatistics& isotp_statistics() const { return rx_.statistics(); }
  /// The route planner (its thresholds).
  const RoutePlanner<S, Traj>& planner() const { return planner_; }

 private:
  enum class JobKind : std::uint8_t { Message, Approach };
  static constexpr std::uint8_t kIdle = 0, kSubmitted = 1, kDone = 2;
  struct Answer {
    route::RouteResult result{route::RouteResult::Accepted};
    std::uint16_t route_id{0};
  };
  struct Observation {
    SupervisorState state{SupervisorState::Init};
    bool pose_fresh{false};
    Pose2<S> pose{};
    std::int64_t t0_us{0};
  };

  /// The progress along the active route at now_us (0.5 % per count) from the snapshot of the
  /// last end_step(); one trajectory sample, taken only when a status frame is sent.
  void update_progress(std::int64_t now_us) {
    if (obs_.state != SupervisorState::Tracking || active_ == nullptr || !(active_len_m_ > route_start_s_m_)) return;
    trajectory::TrajectorySample<S> smp;
    if (active_->sample(m::seconds_from_us<S>(now_us - obs_.t0_us), smp) != Status::Ok) return;
    const S f = m::clamp((smp.s_m - route_start_s_m_) / (active_len_m_ - route_start_s_m_), S(0), S(1));
    // f * 200 rounded to an integer through the seam (us_from_seconds truncates x * 10^6).
    progress_raw_ = static_cast<std::uint8_t>(m::us_from_seconds<S>((f * S(200) + c<S>(0.5)) * c<S>(1e-6)));
  }

  /// Hands the job (message or approach) with the current snapshot to the planning context.
  void post(JobKind kind, std::int64_t now_us) {
    job_kind_ = kind;
    job_tracking_ = obs_.state == SupervisorState::Tracking;
    job_ref_ = active_;
    job_t0_us_ = obs_.t0_us;
    job_t_cut_us_ = now_us;
    job_t_cut_s_ = m::seconds_from_us<S>(now_us - obs_.t0_us);
    job_pose_ = obs_.pose;
    job_pose_fresh_ = obs_.pose_fresh;
    job_.store(kSubmitted, std::memory_order_release);
  }

  /// Swaps the planned buffer in if the state still allows it; the result to answer.
  template <class App>
  route::RouteResult apply(App& ecu, std::int64_t now_us) {
    const Traj& b = bufs_[spare_];
    Status st = Status::NotReady;
    if (job_tracking_) {
      const S v = b.speed_m_s();
      const std::int64_t t_join_us = job_t_cut_us_ + m::us_from_seconds<S>(job_plan_.join_s_m / v);
      if (ecu.state() == SupervisorState::Tracking && ecu.trajectory_t0_us() == job_t0_us_ && now_us < t_join_us) {
        st = ecu.join_trajectory(b, job_t_cut_us_, job_plan_.duration_us);
      }
    } else if (ecu.state() != SupervisorState::Tracking && ecu.state() != SupervisorState::SafeStop) {
      st = ecu.load_trajectory(b, job_plan_.duration_us);
    }
    if (st != Status::Ok) return route::RouteResult::Busy;
    active_ = &b;
    spare_ = 1 - spare_;
    active_len_m_ = b.length_m();
    route_start_s_m_ = job_plan_.route_start_s_m;
    active_plan_ = job_plan_;
    active_start_ = b.size() > 0 ? b.path()[0].start : Pose2<S>{};
    progress_raw_ = 0;
    if (job_kind_ == JobKind::Message) {
      active_raw_ = job_raw_;
      active_id_ = job_raw_.route_id;
      have_attempt_ = false;
      ++stats_.accepted;
    } else {
      ++stats_.approaches;
    }
    return route::RouteResult::Accepted;
  }

  void answer(route::RouteResult r, std::uint16_t id) {
    if (r != route::RouteResult::Accepted) ++stats_.rejected;
    if (n_answers_ >= kAnswerQueue) {
      ++stats_.answers_dropped;
      return;
    }
    answers_[n_answers_++] = Answer{r, id};
  }

  /// Answers TRANSPORT_ERROR for a reception the ISO-TP receiver abandoned (stray consecutive
  /// frames after it, UnexpectedFrame, are only counted by the receiver).
  void take_transport_error() {
    const isotp::Error e = rx_.take_error();
    if (e == isotp::Error::None || e == isotp::Error::UnexpectedFrame) return;
    report_transport_error();
  }

  can::Frame status_frame() {
    using Rs = can::gen::RouteStatus<S>;
    can::Frame f = can::blank_frame(Rs::kMsg);
    (void)can::encode_raw(Rs::kRouteResult, static_cast<std::int64_t>(last_result_), f.data);
    (void)can::encode_raw(Rs::kRouteId, last_id_, f.data);
    (void)can::encode_raw(Rs::kActiveRouteId, active_id_, f.data);
    (void)can::encode_raw(Rs::kRouteProgress, progress_raw_, f.data);
    can::seal(f, counter_);
    counter_ = can::next_counter(counter_);
    ++stats_.status_frames;
    return f;
  }

  RouteNodeConfig<S> cfg_{};
  const Auth* auth_{nullptr};
  Store* store_{nullptr};
  bool configured_{false};
  bool security_ok_{false};
  std::uint32_t last_freshness_{0};
  isotp::Receiver<RxCapacity> rx_{};
  RoutePlanner<S, Traj> planner_{};
  Traj bufs_[2]{};
  std::size_t spare_{0};
  const Traj* active_{nullptr};
  std::uint16_t active_id_{0};
  route::RouteRaw active_raw_{};
  PlannedRoute<S> active_plan_{};
  Pose2<S> active_start_{};
  S active_len_m_{};
  S route_start_s_m_{};
  std::uint8_t progress_raw_{0};
  Observation obs_{};
  bool have_attempt_{false};
  Pose2<S> attempt_pose_{};
  // The job: written by the control context while Idle, by the planning context while Submitted.
  std::atomic<std::uint8_t> job_{kIdle};
  JobKind job_kind_{JobKind::Message};
  std::uint8_t job_msg_[RxCapacity]{};
  std::size_t job_len_{0};
  std::uint16_t job_route_id_{0};
  std::uint32_t job_last_freshness_{0};
  std::uint32_t job_freshness_{0};
  bool job_freshness_advanced_{false};
  bool job_tracking_{false};
  const Traj* job_ref_{nullptr};
  std::int64_t job_t0_us_{0};
  std::int64_t job_t_cut_us_{0};
  S job_t_cut_s_{};
  Pose2<S> job_pose_{};
  bool job_pose_fresh_{false};
  route::RouteRaw job_raw_{};
  PlannedRoute<S> job_plan_{};
  route::RouteResult job_result_{route::RouteResult::Accepted};
  // Answers and the status frame.
  Answer answers_[kAnswerQueue]{};
  std::size_t n_answers_{0};
  route::RouteResult last_result_{route::RouteResult::Accepted};
  std::uint16_t last_id_{0};
  std::uint8_t counter_{0};
  bool have_periodic_{false};
  std::int64_t periodic_due_us_{0};
  RouteNodeStatistics stats_{};
};

}  // namespace ecu
}  // namespace ztrack
