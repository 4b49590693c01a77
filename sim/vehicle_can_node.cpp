// The simulated vehicle as a CAN node (see vehicle_can_node.hpp).
#include "vehicle_can_node.hpp"

#include <algorithm>
#include <cmath>

#include "ztrack/can/messages.hpp"
#include "ztrack/can/signal.hpp"
#include "ztrack/ecu/supervisor.hpp"
#include "ztrack/math/scalar.hpp"

namespace ztrack {
namespace sim {
namespace {

using StCmd = can::gen::SteeringCmd<double>;
using AcCmd = can::gen::AccelCmd<double>;
using CtlSt = can::gen::ControllerStatus<double>;

constexpr int kStateReady = static_cast<int>(can::gen::SupervisorStateValue::kReady);
constexpr int kStateTracking = static_cast<int>(can::gen::SupervisorStateValue::kTracking);
constexpr int kStateSafeStop = static_cast<int>(can::gen::SupervisorStateValue::kSafeStop);
constexpr std::int64_t kMaxPlantStepUs = 1000;  // RK4 step of the real-time plant (the loop's max step)
constexpr std::uint32_t kLockedCyclesToEngage = 5;

// CONTROLLER_STATUS values -> the supervisor's names (the DBC tables are the ecu enums' values).
const char* state_name(int s) {
  return (s >= 0 && s <= 255) ? ecu::to_string(static_cast<ecu::SupervisorState>(s)) : "UNKNOWN";
}

const char* fault_name(int f) {
  return (f >= 0 && f <= 255) ? ecu::to_string(static_cast<ecu::Reason>(f)) : "UNKNOWN";
}

}  // namespace

const char* to_string(VehiclePhase p) {
  switch (p) {
    case VehiclePhase::WaitReady: return "wait_ready";
    case VehiclePhase::Engaging: return "engaging";
    case VehiclePhase::Tracking: return "tracking";
    case VehiclePhase::Settling: return "settling";
    case VehiclePhase::Done: return "done";
  }
  return "unknown";
}

bool VehicleCanNode::configure(const Scenario& s, const SimTrajectory& ref, const VehicleCanOptions& o,
                               std::string& error) {
  if (o.publish_period_us <= 0 || o.ecu_period_us <= 0 || o.lead_us < 0 || o.lead_us >= o.ecu_period_us ||
      o.cmd_timeout_us <= 0 || !(o.engage_timeout_s > 0) || !(o.settle_s >= 0) || !(o.fallback_brake_m_s2 > 0)) {
    error = "vehicle: option out of range";
    return false;
  }
  PlantParams pp = s.plant;
  pp.substeps = 1;  // the node advances in steps of at most kMaxPlantStepUs
  if (!plant_.configure(pp)) {
    error = "vehicle: plant parameters out of range";
    return false;
  }
  vehicle::VehicleNodeConfig<double> nc;
  nc.cmd_timeout_us = o.cmd_timeout_us;
  nc.fallback_brake_m_s2 = o.fallback_brake_m_s2;
  node_ = vehicle::VehicleNode<double>{};
  if (node_.configure(nc) != Status::Ok) {
    error = "vehicle: option out of range";
    return false;
  }
  plant_.reset(s.initial);
  noise_ = GaussianNoise(s.noise.seed);
  s_ = &s;
  ref_ = &ref;
  o_ = o;
  phase_ = VehiclePhase::WaitReady;
  engaged_ = false;
  started_ = false;
  rows_.clear();
  rows_.reserve(static_cast<std::size_t>((s.duration_s + 2.0) * 1e6 / static_cast<double>(o.publish_period_us)) + 16U);
  end_reason_.clear();
  counters_ = Counters{};
  return true;
}

Status VehicleCanNode::set_filters(hal::CanBus& bus) const {
  const hal::CanFilter f[3] = {{StCmd::kMsg.id, 0x7FFU}, {AcCmd::kMsg.id, 0x7FFU}, {CtlSt::kMsg.id, 0x7FFU}};
  return bus.set_filters(f, 3);
}

void VehicleCanNode::handle(const can::Frame& f, std::int64_t now_us) {
  ++counters_.rx;
  const std::size_t row = node_.receive(f, now_us);
  counters_.rx_bad_crc = node_.rx_crc_errors();
  if (row == vehicle::kRxSteeringCmd) {
    // Phase lock: the ECU sent this at its activation, between the last tick and now.
    if (lock_pending_ && started_) {
      const std::int64_t P = o_.publish_period_us;
      const std::int64_t arrival = (now_us + last_tick_us_) / 2;
      const std::int64_t desired = arrival + o_.ecu_period_us - o_.lead_us;
      std::int64_t delta = ((desired - next_pub_us_) % P + P) % P;
      if (delta > P / 2) delta -= P;
      next_pub_us_ += std::clamp<std::int64_t>(delta, -1000, 1000);
      lock_pending_ = false;
      // within one tick of the target (the arrival time is known to a tick)
      const std::int64_t tick_us = std::max<std::int64_t>(now_us - last_tick_us_, 500);
      locked_cycles_ = (delta >= -tick_us && delta <= tick_us) ? locked_cycles_ + 1U : 0U;
    }
  } else if (row == vehicle::kRxControllerStatus) {
    ecu_state_ = node_.received().status.state;
    ecu_fault_ = node_.received().status.fault;
    if (ecu_state_ == kStateReady) saw_ready_ = true;
    if (ecu_state_ == kStateTracking) tracking_seen_now_ = true;
  }
}

VehicleCanNode::RemoteEcuOutput VehicleCanNode::RemoteEcu::step(std::int64_t t_us,
                                                                const app::Measurement<double>& meas) {
  RemoteEcuOutput out;
  if (t_us >= n_.next_pub_us_) {
    n_.publish(t_us, meas, bus_);
    out.published = true;
  }
  const vehicle::VehicleCommand<double> v = n_.node_.command(t_us, meas.v_m_s);
  if (v.fallback_braking) ++n_.counters_.stale_command_ticks;
  out.cmd.steer_rad = meas.steer_rad;
  out.cmd.steer_rate_rad_s = v.steer_rate_rad_s;
  out.cmd.accel_m_s2 = v.accel_m_s2;
  return out;
}

void VehicleCanNode::publish(std::int64_t now_us, const app::Measurement<double>& meas, hal::CanBus& bus) {
  const double t_track_s = engaged_ ? static_cast<double>(now_us - t0_us_) * 1e-6 : 0.0;
  vehicle::PublishRequest req;
  const bool engage = phase_ == VehiclePhase::Engaging || phase_ == VehiclePhase::Tracking;
  req.engage = engage ? can::gen::EngageReqValue::kEngage : can::gen::EngageReqValue::kNone;
  req.vehicle_state = !(o_.stop_state_at_s >= 0 && engaged_ && t_track_s >= o_.stop_state_at_s);
  const vehicle::SensedState<double> sensed{meas.x_m, meas.y_m, meas.psi_rad, meas.v_m_s, meas.steer_rad};
  can::Frame frames[vehicle::VehicleNode<double>::kMaxTxPerPublication];
  const std::size_t n = node_.publish(sensed, req, frames, vehicle::VehicleNode<double>::kMaxTxPerPublication);
  for (std::size_t i = 0; i < n; ++i) {
    if (bus.send(frames[i]) == Status::Ok) {
      ++counters_.tx;
    } else {
      ++counters_.tx_failed;
    }
  }
  ++counters_.publications;
  last_pub_us_ = now_us;
  next_pub_us_ += o_.publish_period_us;
  if (next_pub_us_ <= now_us) next_pub_us_ = now_us + o_.publish_period_us;  // overrun: no burst
  lock_pending_ = true;
}

void VehicleCanNode::log_row(std::int64_t pub_us, const PlantState& ps) {
  LogRow r;
  r.t_s = static_cast<double>(pub_us - t0_us_) * 1e-6;
  r.x_m = ps.x_m;
  r.y_m = ps.y_m;
  r.psi_rad = ps.psi_rad;
  r.v_m_s = ps.v_m_s;
  r.steer_rad = ps.steer_rad;
  const vehicle::VehicleRxValues<double>& cmd = node_.received();
  r.steer_rate_rad_s = cmd.steering.active ? cmd.steering.rate_rad_s : 0.0;
  r.accel_m_s2 = cmd.accel.active ? cmd.accel.accel_m_s2 : 0.0;
  ReferenceDerivatives<double> d;
  r.status = ref_->evaluate(r.t_s, d);
  r.x_ref_m = d.p_m.x();
  r.y_ref_m = d.p_m.y();
  // eps-point of the vehicle and eps-trajectory of the reference (eq:eps-trajectory)
  const double eps = s_->app.eps.eps_m;
  const double psi_r = std::atan2(d.v_m_s.y(), d.v_m_s.x());
  r.q_eps_x_m = ps.x_m + eps * std::cos(ps.psi_rad);
  r.q_eps_y_m = ps.y_m + eps * std::sin(ps.psi_rad);
  r.q_epsr_x_m = d.p_m.x() + eps * std::cos(psi_r);
  r.q_epsr_y_m = d.p_m.y() + eps * std::sin(psi_r);
  r.in_proven_region = std::fabs(m::wrap_pi(psi_r - ps.psi_rad)) < 0.5 * m::pi<double>();
  r.error_m = std::hypot(ps.x_m - d.p_m.x(), ps.y_m - d.p_m.y());
  rows_.push_back(r);
}

void VehicleCanNode::finish(const std::string& why) {
  if (end_reason_.empty()) end_reason_ = why;
  phase_ = VehiclePhase::Done;
}

bool VehicleCanNode::tick(std::int64_t now_us, hal::CanBus& bus) {
  if (phase_ == VehiclePhase::Done || s_ == nullptr) return false;
  if (!started_) {
    started_ = true;
    first_tick_us_ = now_us;
    last_tick_us_ = now_us;
    next_pub_us_ = now_us;
  }
  tracking_seen_now_ = false;
  can::Frame f;
  for (int i = 0; i < 64 && bus.poll(f); ++i) handle(f, now_us);

  // Phase transitions on what the ECU reports.
  if ((phase_ == VehiclePhase::WaitReady || phase_ == VehiclePhase::Engaging) && tracking_seen_now_) {
    engaged_ = true;
    t0_us_ = last_pub_us_;  // the pose the ECU engaged on
    // the world starts moving there, coasting until the first period holds the ECU's command
    loop_.start(t0_us_, kMaxPlantStepUs);
    phase_ = VehiclePhase::Tracking;
  } else if (phase_ == VehiclePhase::WaitReady && saw_ready_ && locked_cycles_ >= kLockedCyclesToEngage) {
    // engage only once the publications are phase-locked to the ECU: the time mapping
    // t0 (below) then holds for the whole run
    phase_ = VehiclePhase::Engaging;
  }
  if ((phase_ == VehiclePhase::WaitReady || phase_ == VehiclePhase::Engaging) &&
      static_cast<double>(now_us - first_tick_us_) * 1e-6 >= o_.engage_timeout_s) {
    finish("ECU never engaged");
    return false;
  }

  // The end of the run, decided on what the ECU reported and the state the last period left.
  if (phase_ == VehiclePhase::Tracking) {
    const double t_s = static_cast<double>(now_us - t0_us_) * 1e-6;
    const bool override_duration = o_.duration_s >= 0;
    const double dur = override_duration ? o_.duration_s : s_->duration_s;
    if (ecu_state_ != kStateTracking) {
      end_reason_ = std::string("ECU left TRACKING: ") + state_name(ecu_state_) + " " + fault_name(ecu_fault_);
      phase_ = VehiclePhase::Settling;
      settle_start_us_ = now_us;
    } else if (override_duration && t_s >= dur) {
      finish("duration reached");
      return false;
    } else if (!override_duration && t_s >= dur + 1.0) {
      end_reason_ = "ECU still TRACKING 1 s after the scenario's duration";
      phase_ = VehiclePhase::Settling;
      settle_start_us_ = now_us;
    }
  }
  if (phase_ == VehiclePhase::Settling) {
    const bool stopped = plant_.state().v_m_s <= 0.05 && ecu_state_ != kStateSafeStop;
    const bool over = o_.duration_s >= 0 && static_cast<double>(now_us - t0_us_) * 1e-6 >= o_.duration_s;
    if (stopped || over || static_cast<double>(now_us - settle_start_us_) * 1e-6 >= o_.settle_s) {
      finish(end_reason_);
      return false;
    }
  }

  const auto sensor = [this](const PlantState& x) { return measure(x, s_->noise, noise_); };
  if (phase_ == VehiclePhase::Tracking || phase_ == VehiclePhase::Settling) {
    // One period of the closed loop: the plant catches up to now, the remote ECU is the
    // controller, the log row of each publication while TRACKING is the hook.
    RemoteEcu ecu(*this, bus);
    const auto hook = [this](std::int64_t, std::int64_t t_us, const PlantState& x, const RemoteEcuOutput& out) {
      if (out.published && phase_ == VehiclePhase::Tracking) log_row(t_us, x);
    };
    if (loop_.period(now_us, ecu, plant_, sensor, hook) != Status::Ok) {
      finish("plant state not finite");
      return false;
    }
  } else if (now_us >= next_pub_us_) {
    publish(now_us, sensor(plant_.state()), bus);  // the world is frozen until engagement
  }
  last_tick_us_ = now_us;
  return true;
}

Summary VehicleCanNode::summary() const {
  Summary sum;
  if (s_ == nullptr) return sum;
  sum.scenario = s_->name;
  sum.controller = app::to_string(s_->app.controller);
  sum.discretisation = app::to_string(s_->app.discretisation);
  sum.rate_hz = s_->rate_hz;
  sum.period_us = s_->app.period_us;
  sum.duration_s = rows_.empty() ? 0.0 : rows_.back().t_s;
  sum.path_end_s = ref_->duration_s();
  sum.path_length_m = ref_->length_m();
  sum.noise = s_->noise.enabled();
  sum.seed = s_->noise.seed;
  sum.steps = static_cast<std::int64_t>(rows_.size());
  for (const LogRow& r : rows_) {
    sum.max_abs_steer_rate_rad_s = std::max(sum.max_abs_steer_rate_rad_s, std::fabs(r.steer_rate_rad_s));
    sum.max_abs_accel_m_s2 = std::max(sum.max_abs_accel_m_s2, std::fabs(r.accel_m_s2));
    if (!r.in_proven_region) ++sum.steps_outside_proven_region;
  }
  summarise(rows_, sum.path_end_s, sum);
  return sum;
}

}  // namespace sim
}  // namespace ztrack
