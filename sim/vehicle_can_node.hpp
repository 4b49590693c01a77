// The simulated vehicle as a CAN node: the core's vehicle::VehicleNode (publishes
// ENGAGE_REQUEST, VEHICLE_STATE and POSE_XY/POSE_HEADING with alive counters and CRCs,
// checks and decodes STEERING_CMD, ACCEL_CMD and CONTROLLER_STATUS into the effective
// actuator command) driven in real time. Each tick while the world runs is one period of
// the core's closed loop (loop::ClosedLoop::period, core/include/ztrack/loop/closed_loop.hpp):
// the plant catches up to the tick's time under the command held since the last tick (RK4
// steps of at most 1 ms), the sensor measures it, the controller is the remote ECU
// (RemoteEcu: publishes the measurement through the VehicleNode when due and returns the
// command last received over the bus, with the node's command timeout and fallback
// braking), and the hook logs. This file adds the phase lock of the publications, the
// phases of the run and the figures. Bus-agnostic
// (any hal::CanBus): `ztrack-sim vehicle` runs it on SocketCAN, `ztrack-sim sitl`
// on an in-memory loopback. Host code.
//
// Timing. The plant is frozen at the scenario's initial state until the ECU reports
// TRACKING (the simulated world starts at engagement). The node publishes every
// publish_period_us and phase-locks its publications to lead_us before the ECU's
// activations (estimated from the arrival of STEERING_CMD), so the pose the ECU uses is
// about lead_us old. The reference clock of the log is t0 = the publication time of the
// pose the ECU engaged on, so the logged error |x(t) - x_r(t - t0)| is the error the ECU
// itself tracks (docs/linux-platform.md). The node requests ENGAGE only after the lock
// has held for 5 publications.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ztrack/app/control_types.hpp"
#include "ztrack/hal/can_bus.hpp"
#include "ztrack/loop/closed_loop.hpp"
#include "ztrack/vehicle/vehicle_node.hpp"
#include "ztrack/sim/plant.hpp"
#include "ztrack/sim/reference_build.hpp"
#include "ztrack/sim/run.hpp"
#include "ztrack/sim/scenario.hpp"

namespace ztrack {
namespace sim {

struct VehicleCanOptions {
  double duration_s{-1.0};         ///< tracking time after engagement; < 0: the scenario's duration_s
  double stop_state_at_s{-1.0};    ///< stop publishing VEHICLE_STATE this long after engagement (< 0: never)
  double engage_timeout_s{20.0};   ///< give up if the ECU has not engaged by then (from the first tick)
  double settle_s{4.0};            ///< after TRACKING ends, keep serving the ECU's stop this long at most
  std::int64_t publish_period_us{10000};
  std::int64_t lead_us{3000};      ///< publish this long before the ECU's expected activation
  std::int64_t ecu_period_us{10000};
  std::int64_t cmd_timeout_us{50000};  ///< older commands are ignored: the vehicle brakes by itself
  double fallback_brake_m_s2{2.0};     ///< the vehicle's own braking without a fresh command
};

enum class VehiclePhase : std::uint8_t { WaitReady, Engaging, Tracking, Settling, Done };

/// Short name of a phase for logs.
const char* to_string(VehiclePhase p);

class VehicleCanNode {
 public:
  /// Stores scenario, reference (kept by pointer) and options; false with a message if
  /// the plant refuses its parameters or an option is out of range.
  bool configure(const Scenario& s, const SimTrajectory& ref, const VehicleCanOptions& o, std::string& error);
  /// Installs the node's receive filters (STEERING_CMD, ACCEL_CMD, CONTROLLER_STATUS).
  Status set_filters(hal::CanBus& bus) const;
  /// One real-time tick at now_us (monotonic): read frames, integrate the plant since
  /// the last tick, publish when due. Returns false once the run is over (phase Done).
  bool tick(std::int64_t now_us, hal::CanBus& bus);

  VehiclePhase phase() const { return phase_; }
  bool engaged() const { return engaged_; }
  /// Log rows, one per publication while the ECU was TRACKING.
  const std::vector<LogRow>& rows() const { return rows_; }
  /// Error figures of the tracking part (sim library's summarise()).
  Summary summary() const;
  /// Why the run ended ("trajectory complete", "ECU left TRACKING: SAFE_STOP VEHICLE_STATE_TIMEOUT", ...).
  const std::string& end_reason() const { return end_reason_; }
  const PlantState& plant_state() const { return plant_.state(); }
  /// Last CONTROLLER_STATUS seen: supervisor state and fault code (DBC values), -1 if none.
  int ecu_state() const { return ecu_state_; }
  int ecu_fault() const { return ecu_fault_; }

  struct Counters {
    std::uint64_t tx{0}, tx_failed{0}, rx{0}, rx_bad_crc{0}, stale_command_ticks{0}, publications{0};
  };
  const Counters& counters() const { return counters_; }

 private:
  /// What the remote ECU gives the loop in one period.
  struct RemoteEcuOutput {
    app::ActuatorCommand<double> cmd{};  ///< the effective command (VehicleNode::command)
    bool published{false};               ///< this period's measurement was published
  };
  /// The remote ECU as the closed loop's controller: step(t_us, meas) publishes meas when
  /// a publication is due and returns the command the node last received over the bus
  /// (the ECU's request while fresh, else coasting or the fallback braking).
  class RemoteEcu {
   public:
    RemoteEcu(VehicleCanNode& n, hal::CanBus& bus) : n_(n), bus_(bus) {}
    /// One period: publication when due, then the command to hold until the next tick.
    RemoteEcuOutput step(std::int64_t t_us, const app::Measurement<double>& meas);

   private:
    VehicleCanNode& n_;
    hal::CanBus& bus_;
  };

  void handle(const can::Frame& f, std::int64_t now_us);
  void publish(std::int64_t now_us, const app::Measurement<double>& meas, hal::CanBus& bus);
  void log_row(std::int64_t pub_us, const PlantState& ps);
  void finish(const std::string& why);

  const Scenario* s_{nullptr};
  const SimTrajectory* ref_{nullptr};
  VehicleCanOptions o_{};
  Plant plant_{};
  loop::ClosedLoop<double> loop_{};  ///< the world's closed loop, started at engagement
  GaussianNoise noise_{1};
  VehiclePhase phase_{VehiclePhase::WaitReady};
  bool engaged_{false};
  bool started_{false};
  std::int64_t first_tick_us_{0};
  std::int64_t last_tick_us_{0};
  std::int64_t next_pub_us_{0};
  std::int64_t last_pub_us_{0};
  std::int64_t t0_us_{0};
  std::int64_t settle_start_us_{0};
  bool lock_pending_{true};
  std::uint32_t locked_cycles_{0};  ///< consecutive publications within one tick of the lock target
  vehicle::VehicleNode<double> node_{};
  int ecu_state_{-1}, ecu_fault_{-1};
  bool saw_ready_{false};
  bool tracking_seen_now_{false};
  std::vector<LogRow> rows_;
  std::string end_reason_;
  Counters counters_{};
};

}  // namespace sim
}  // namespace ztrack
