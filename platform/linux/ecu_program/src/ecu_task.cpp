// The ECU activity of the fixed-rate loop (see ecu_task.hpp).
#include "ztrack/ecu_program/ecu_task.hpp"

#include <cerrno>
#include <cstring>

#include "ztrack/can/messages.hpp"
#include "ztrack/platform/linux/error_frame.hpp"
#include "ztrack/platform/linux/process_cli.hpp"

namespace ztrack {
namespace ecu_program {

namespace {

void hex(const can::Frame& f, char* out) {
  static const char* const d = "0123456789ABCDEF";
  for (std::size_t i = 0; i < f.len; ++i) {
    out[2 * i] = d[f.data[i] >> 4];
    out[2 * i + 1] = d[f.data[i] & 0xF];
  }
  out[2 * f.len] = '\0';
}

}  // namespace

std::FILE* open_step_log(const std::string& path, std::string& error) {
  std::FILE* log = std::fopen(path.c_str(), "w");
  if (log == nullptr) {
    error = "cannot write " + path + ": " + std::strerror(errno);
    return nullptr;
  }
  static char buf[1 << 16];
  std::setvbuf(log, buf, _IOFBF, sizeof buf);
  std::fprintf(log, "t_us,state,reason,steer_active,steer_rad,steer_rate_rad_s,accel_active,standstill,"
                    "accel_m_s2,error_m,steer_frame,accel_frame,"
                    "ref_s_m,ref_x_m,ref_y_m,ref_psi_rad,ref_kappa_per_m,ref_v_m_s\n");
  return log;
}

EcuTask::EcuTask(Ecu& ecu, hal::CanBus& bus, std::int64_t period_us, std::int64_t shutdown_max_us, std::FILE* log,
                 const char* who)
    : ecu_(ecu),
      bus_(bus),
      period_us_(period_us),
      shutdown_max_us_(shutdown_max_us),
      log_(log),
      who_(who),
      last_bus_(bus.state()) {}

bool EcuTask::in_control() const {
  return ecu_.state() == ecu::SupervisorState::Tracking || ecu_.state() == ecu::SupervisorState::SafeStop;
}

bool EcuTask::step(std::int64_t now_us) {
  if (t_first_us_ < 0) t_first_us_ = now_us;
  {
    const hal::BusState before = bus_.state();
    bus_.service(now_us);
    if (bus_.state() != before) note_bus(now_us, before);
  }
  std::size_t n_rx = 0;
  while (n_rx < kMaxRx && bus_.poll(rx_[n_rx])) ++n_rx;
  if (bus_.state() != last_bus_) note_bus(now_us, last_bus_);

  handle_stop(now_us);

  StepInputs in;
  in.now_us = now_us;
  in.bus_off = bus_.state() == hal::BusState::BusOff || bus_.state() == hal::BusState::Down;
  in.overruns = loop_ != nullptr ? static_cast<std::uint32_t>(loop_->stats().overruns) : 0U;
  in.local_stop = ecu_.safe_stop_request();
  if (ext_ != nullptr) ext_->before_step(ecu_, now_us);
  const std::size_t n_tx = run_ecu_step(ecu_, in, rx_, n_rx, tx_, Ecu::kMaxTxPerStep);
  const std::uint8_t failed = send_and_log(now_us, n_tx);
  if (rec_ != nullptr) rec_->step(in, rx_, n_rx, tx_, n_tx, failed);
  if (ext_ != nullptr) {
    const std::size_t n_ext = ext_->after_step(ecu_, now_us, ext_tx_, StepExtension::kMaxTx);
    for (std::size_t i = 0; i < n_ext; ++i) {
      if (bus_.send(ext_tx_[i]) == Status::Ok) {
        ++tx_ok_;
      } else {
        ++tx_failed_;
      }
    }
  }
  track(now_us);
  if (stopping_) {
    if (!in_control()) return false;
    if (now_us - stop_us_ >= shutdown_max_us_) {
      std::fprintf(stderr, "%s: t=%.3f s: shutdown bound of %.1f s reached in %s\n", who_, rel(now_us),
                   static_cast<double>(shutdown_max_us_) * 1e-6, ecu::to_string(ecu_.state()));
      return false;
    }
  }
  return true;
}

void EcuTask::handle_stop(std::int64_t now_us) {
  const bool by_signal = platform::stop_requested();
  const bool stop_now = by_signal || (stop_after_us_ > 0 && now_us - t_first_us_ >= stop_after_us_);
  if (!stop_now || stopping_) return;
  stopping_ = true;
  stop_us_ = now_us;
  std::fprintf(stderr, "%s: t=%.3f s: stop requested (%s) in %s: %s\n", who_, rel(now_us),
               by_signal ? "signal" : "--duration", ecu::to_string(ecu_.state()),
               in_control() ? "safe stop (SHUTDOWN), braking to standstill" : "vehicle not under control, exiting");
  // the ECU's local stop input: TRACKING -> SAFE_STOP, READY -> INIT, never engages again
  if (ecu_.request_safe_stop(ecu::Reason::Shutdown) != Status::Ok) {
    std::fprintf(stderr, "%s: safe-stop request refused\n", who_);
  }
}

std::uint8_t EcuTask::send_and_log(std::int64_t now_us, std::size_t n_tx) {
  char steer_hex[17] = "";
  char accel_hex[17] = "";
  std::uint8_t failed = 0;
  for (std::size_t i = 0; i < n_tx; ++i) {
    if (bus_.send(tx_[i]) == Status::Ok) {
      ++tx_ok_;
      if (tx_[i].id == can::gen::SteeringCmd<double>::kMsg.id) hex(tx_[i], steer_hex);
      if (tx_[i].id == can::gen::AccelCmd<double>::kMsg.id) hex(tx_[i], accel_hex);
    } else {
      ++tx_failed_;
      failed = static_cast<std::uint8_t>(failed | (1U << i));
    }
  }
  if (log_ == nullptr) return failed;
  const auto& d = ecu_.diagnostics();
  std::fprintf(log_, "%lld,%s,%s,%d,%.9g,%.9g,%d,%d,%.9g,%.9g,%s,%s,", static_cast<long long>(now_us),
               ecu::to_string(ecu_.state()), ecu::to_string(ecu_.reason()), d.steer_active ? 1 : 0, d.cmd.steer_rad,
               d.cmd.steer_rate_rad_s, d.accel_active ? 1 : 0, d.standstill_req ? 1 : 0, d.cmd.accel_m_s2,
               d.tracking_error_m, steer_hex, accel_hex);
  // the active reference at this step's time while TRACKING (the join figures of docs/routes-vm.md)
  trajectory::TrajectorySample<double> r;
  const Trajectory* ref = ecu_.trajectory();
  if (ecu_.state() == ecu::SupervisorState::Tracking && ref != nullptr &&
      ref->sample(static_cast<double>(now_us - ecu_.trajectory_t0_us()) * 1e-6, r) == Status::Ok) {
    std::fprintf(log_, "%.15g,%.15g,%.15g,%.15g,%.15g,%.15g\n", r.s_m, r.d.p_m.x(), r.d.p_m.y(), r.psi_rad,
                 r.kappa_per_m, r.d.v_m_s.norm());
  } else {
    std::fprintf(log_, ",,,,,\n");
  }
  return failed;
}

void EcuTask::print_summary(std::FILE* out) const {
  const auto& d = ecu_.diagnostics();
  std::fprintf(out,
               "%s summary: states %s; faults %u; final state %s (reason %s); final tracking error "
               "%.4f m (last TRACKING step), max %.4f m; %u steps, %u TRACKING; rx %u (rejected %u, unknown %u), "
               "tx %llu (failed %llu)",
               who_, visited_, faults_, ecu::to_string(ecu_.state()), ecu::to_string(ecu_.reason()), final_error_m_,
               max_error_m_, d.steps, d.controller_steps, d.rx_frames, d.rx_rejected, d.rx_unknown, tx_ok_,
               tx_failed_);
  const hal::BusStatistics c = bus_.statistics();
  std::fprintf(out, "; bus %s, down events %llu, reopens %llu, rx drops %llu", platform::to_string(bus_.state()),
               static_cast<unsigned long long>(c.down_events), static_cast<unsigned long long>(c.reopens),
               static_cast<unsigned long long>(c.rx_dropped));
  std::fprintf(out, "\n");
}

void EcuTask::note_bus(std::int64_t now_us, hal::BusState before) {
  std::fprintf(stderr, "%s: t=%.3f s: bus %s -> %s%s%s\n", who_, rel(now_us), platform::to_string(before),
               platform::to_string(bus_.state()), bus_.last_error()[0] ? ": " : "", bus_.last_error());
  last_bus_ = bus_.state();
}

void EcuTask::track(std::int64_t now_us) {
  const ecu::SupervisorState st = ecu_.state();
  const auto& d = ecu_.diagnostics();
  if (st == ecu::SupervisorState::Tracking) {
    final_error_m_ = d.tracking_error_m;
    if (d.tracking_error_m > max_error_m_) max_error_m_ = d.tracking_error_m;
  }
  if (have_state_ && st == last_state_) return;
  const ecu::Reason r = ecu_.reason();
  if (!have_state_) {
    std::fprintf(stderr, "%s: t=%.3f s: state %s\n", who_, rel(now_us), ecu::to_string(st));
  } else {
    std::fprintf(stderr, "%s: t=%.3f s: %s -> %s (reason %s; pose %s, vehicle state %s, engage %s)\n", who_,
                 rel(now_us), ecu::to_string(last_state_), ecu::to_string(st), ecu::to_string(r),
                 d.pose_fresh ? "ok" : "stale", d.vehicle_state_fresh ? "ok" : "stale",
                 d.engage_fresh ? "ok" : "stale");
    if (st == ecu::SupervisorState::SafeStop || st == ecu::SupervisorState::Fault) {
      std::fprintf(stderr, "%s: t=%.3f s: %s because %s%s\n", who_, rel(now_us), ecu::to_string(st),
                   ecu::to_string(r), ecu::is_fault(r) ? " (fault)" : "");
      if (ecu::is_fault(r) && st == ecu::SupervisorState::SafeStop) ++faults_;
    }
  }
  std::size_t len = std::strlen(visited_);
  std::snprintf(visited_ + len, sizeof visited_ - len, "%s%s", len ? ">" : "", ecu::to_string(st));
  last_state_ = st;
  have_state_ = true;
}

}  // namespace ecu_program
}  // namespace ztrack
