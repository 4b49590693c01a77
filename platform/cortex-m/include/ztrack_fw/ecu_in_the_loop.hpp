// The ECU in the loop as a controller: out = step(t_us, meas) runs the whole ECU step
// between a simulated vehicle and the plant, through CAN frames. Each call: the
// vehicle (vehicle::VehicleNode) publishes ENGAGE_REQUEST / VEHICLE_STATE / POSE_XY /
// POSE_HEADING from meas on the in-memory loopback bus, the ECU (ecu::EcuApp: receive
// checks, pairing, supervisor, controller, limiter, encode) steps on what it received
// and sends its commands back, and the vehicle turns them into the actuator command the
// plant applies (with its own command timeout and fallback braking).
//
// It has the shape of the closed loop's Controller (meas = sensor(state);
// out = controller.step(t_us, meas); plant.advance(out.cmd)), so any loop that runs the
// controller alone runs the ECU too. The vehicle requests ENGAGE once the ECU reports
// READY (an engage edge, as a driver would). Freestanding: no heap, no OS.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/app/control_types.hpp"
#include "ztrack/can/frame.hpp"
#include "ztrack/can/messages_generated.hpp"
#include "ztrack/ecu/supervisor.hpp"
#include "ztrack/hal/loopback_bus.hpp"
#include "ztrack/status.hpp"
#include "ztrack/vehicle/vehicle_node.hpp"

namespace ztrack_fw {

/// What one ECU-in-the-loop step gives the plant and the loop's figures.
template <class S>
struct EcuLoopOutput {
  ztrack::app::ActuatorCommand<S> cmd{};  ///< the vehicle's effective command (rate, accel)
  ztrack::Status status{ztrack::Status::NotReady};  ///< the controller's status this step (NotReady if not run)
  struct {
    S error_m{};  ///< the ECU's tracking error (controller diag.error_m), 0 before tracking
  } diag;
  ztrack::ecu::SupervisorState state{ztrack::ecu::SupervisorState::Init};  ///< ECU state after the step
  bool fallback_braking{false};  ///< the vehicle braked by itself (no fresh ACCEL_CMD)
};

/// ECU + vehicle node + loopback bus as one Controller; Ecu is an ecu::EcuApp instance.
template <class S, class Ecu, std::size_t BusCapacity = 16>
class EcuInTheLoop {
 public:
  EcuInTheLoop(Ecu& ecu, ztrack::vehicle::VehicleNode<S>& vehicle) : ecu_(ecu), veh_(vehicle) {}
  EcuInTheLoop(const EcuInTheLoop&) = delete;
  EcuInTheLoop& operator=(const EcuInTheLoop&) = delete;

  /// Stops (false) or resumes the vehicle's POSE_XY/POSE_HEADING publications (stale-pose tests).
  void set_pose_publication(bool on) { pose_on_ = on; }
  /// Stops (false) or resumes VEHICLE_STATE.
  void set_vehicle_state_publication(bool on) { state_on_ = on; }

  /// One period at t_us: vehicle frames out of meas, the ECU step, the vehicle's command back.
  EcuLoopOutput<S> step(std::int64_t t_us, const ztrack::app::Measurement<S>& meas) {
    ztrack::vehicle::PublishRequest req;
    req.engage = engage_ ? ztrack::can::gen::EngageReqValue::kEngage : ztrack::can::gen::EngageReqValue::kNone;
    req.pose = pose_on_;
    req.vehicle_state = state_on_;
    const ztrack::vehicle::SensedState<S> sensed{meas.x_m, meas.y_m, meas.psi_rad, meas.v_m_s, meas.steer_rad};
    ztrack::can::Frame f[ztrack::vehicle::VehicleNode<S>::kMaxTxPerPublication];
    const std::size_t n_pub = veh_.publish(sensed, req, f, ztrack::vehicle::VehicleNode<S>::kMaxTxPerPublication);
    for (std::size_t i = 0; i < n_pub; ++i) link_.b().send(f[i]);

    std::size_t n_rx = 0;
    while (n_rx < BusCapacity && link_.a().poll(rx_[n_rx])) ++n_rx;
    const std::uint32_t ctl_steps = ecu_.diagnostics().controller_steps;
    const std::size_t n_tx = ecu_.step(t_us, rx_, n_rx, tx_, Ecu::kMaxTxPerStep);
    for (std::size_t i = 0; i < n_tx; ++i) link_.a().send(tx_[i]);

    ztrack::can::Frame in;
    while (link_.b().poll(in)) veh_.receive(in, t_us);
    const int st = veh_.received().status.state;
    if (st == static_cast<int>(ztrack::can::gen::SupervisorStateValue::kReady)) engage_ = true;
    if (st != static_cast<int>(ztrack::can::gen::SupervisorStateValue::kReady) &&
        st != static_cast<int>(ztrack::can::gen::SupervisorStateValue::kTracking)) {
      engage_ = false;  // a new engagement needs READY again (and so a new edge)
    }

    const ztrack::vehicle::VehicleCommand<S> c = veh_.command(t_us, meas.v_m_s);
    EcuLoopOutput<S> out;
    out.cmd.steer_rad = c.steer_rad;
    out.cmd.steer_rate_rad_s = c.steer_rate_rad_s;
    out.cmd.accel_m_s2 = c.accel_m_s2;
    out.cmd.gear = c.gear;
    out.fallback_braking = c.fallback_braking;
    out.status = ecu_.diagnostics().controller_steps != ctl_steps ? ecu_.diagnostics().controller_status
                                                                  : ztrack::Status::NotReady;
    out.diag.error_m = ecu_.diagnostics().tracking_error_m;
    out.state = ecu_.state();
    return out;
  }

  /// The bus between the two nodes (a: ECU side, b: vehicle side).
  ztrack::hal::LoopbackLink<BusCapacity>& link() { return link_; }

 private:
  Ecu& ecu_;
  ztrack::vehicle::VehicleNode<S>& veh_;
  ztrack::hal::LoopbackLink<BusCapacity> link_{};
  ztrack::can::Frame rx_[BusCapacity]{};
  ztrack::can::Frame tx_[Ecu::kMaxTxPerStep]{};
  bool engage_{false};
  bool pose_on_{true};
  bool state_on_{true};
};

}  // namespace ztrack_fw
