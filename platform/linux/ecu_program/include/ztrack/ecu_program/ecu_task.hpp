// The ECU activity of a fixed-rate loop (platform::PeriodicTask), one activation per
// control period: service the bus, drain the received frames, pass the bus state and the
// loop's overrun count to the application, EcuApp::step, send what it returns, log the
// step, report every supervisor transition and bus-state change, and handle the stop: on SIGINT/SIGTERM
// (platform::stop_requested) or after the deadline it sets the application's local
// safe-stop input (EcuApp::request_safe_stop(SHUTDOWN)) and ends the loop once the
// vehicle is no longer under control, or after the shutdown bound. ztrack-ecu runs it on
// SocketCAN, ztrack-sim sitl on the in-memory loopback bus.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "ztrack/can/frame.hpp"
#include "ztrack/ecu_program/ecu_candump.hpp"
#include "ztrack/ecu_program/ecu_stack.hpp"
#include "ztrack/hal/can_bus.hpp"
#include "ztrack/platform/linux/fixed_rate_loop.hpp"

namespace ztrack {
namespace ecu_program {

/// What EcuTask runs around each EcuApp::step besides the bus (the route channel, EcuRoutes):
/// before_step at the step boundary, after_step with room for its frames, which are sent after
/// the step's own (and are not in the step log nor the candump step record).
class StepExtension {
 public:
  /// Frames after_step may write.
  static constexpr std::size_t kMaxTx = 8;
  virtual ~StepExtension() = default;
  virtual void before_step(Ecu& ecu, std::int64_t now_us) = 0;
  virtual std::size_t after_step(const Ecu& ecu, std::int64_t now_us, can::Frame* tx, std::size_t cap) = 0;
};

/// Opens `path` for the per-step CSV log (large buffer, header row written); nullptr with
/// a message on failure.
std::FILE* open_step_log(const std::string& path, std::string& error);

class EcuTask final : public platform::PeriodicTask {
 public:
  /// Frames drained per activation at most.
  static constexpr std::size_t kMaxRx = 64;

  /// `who` prefixes the task's stderr lines ("ztrack-ecu"); `bus` is any hal::CanBus
  /// (SocketCAN in ztrack-ecu, the loopback in ztrack-sim sitl); `log` may be null.
  EcuTask(Ecu& ecu, hal::CanBus& bus, std::int64_t period_us, std::int64_t shutdown_max_us, std::FILE* log,
          const char* who);

  const char* name() const override { return who_; }
  std::int64_t period_us() const override { return period_us_; }
  /// One activation at now_us; false ends the loop (after the stop, see above).
  bool step(std::int64_t now_us) override;

  /// The loop whose overrun count is reported to the application (may stay unset).
  void set_loop(const platform::FixedRateLoop* loop) { loop_ = loop; }
  /// Records every step into this candump log (may stay unset; docs/replay.md).
  void set_candump(EcuCandumpRecorder* rec) { rec_ = rec; }
  /// Runs ext around every step (may stay unset: the ECU without routes over CAN).
  void set_extension(StepExtension* ext) { ext_ = ext; }
  /// Stop (as on SIGTERM) this long after the first activation (0: never).
  void set_deadline(std::int64_t stop_after_us) { stop_after_us_ = stop_after_us; }
  /// True while the vehicle is under the ECU's control (TRACKING or SAFE_STOP).
  bool in_control() const;
  /// The summary line: states visited, faults, final state, errors, rx/tx counts, bus.
  void print_summary(std::FILE* out) const;

 private:
  double rel(std::int64_t now_us) const { return static_cast<double>(now_us - t_first_us_) * 1e-6; }
  void note_bus(std::int64_t now_us, hal::BusState before);
  void handle_stop(std::int64_t now_us);
  /// Sends tx_[0..n_tx) and logs the step; returns the mask of the frames the bus refused.
  std::uint8_t send_and_log(std::int64_t now_us, std::size_t n_tx);
  void track(std::int64_t now_us);

  Ecu& ecu_;
  hal::CanBus& bus_;
  std::int64_t period_us_;
  std::int64_t shutdown_max_us_;
  std::FILE* log_;
  const char* who_;
  const platform::FixedRateLoop* loop_{nullptr};
  EcuCandumpRecorder* rec_{nullptr};
  StepExtension* ext_{nullptr};
  can::Frame ext_tx_[StepExtension::kMaxTx]{};
  can::Frame rx_[kMaxRx]{};
  can::Frame tx_[Ecu::kMaxTxPerStep]{};
  std::int64_t t_first_us_{-1};
  std::int64_t stop_after_us_{0};
  bool stopping_{false};
  std::int64_t stop_us_{0};
  hal::BusState last_bus_{hal::BusState::Ok};  // set from the bus in the constructor
  bool have_state_{false};
  ecu::SupervisorState last_state_{ecu::SupervisorState::Init};
  char visited_[512]{};
  unsigned faults_{0};
  double final_error_m_{0.0};
  double max_error_m_{0.0};
  unsigned long long tx_ok_{0};
  unsigned long long tx_failed_{0};
};

}  // namespace ecu_program
}  // namespace ztrack
