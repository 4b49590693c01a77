// The paper scenario with the whole ECU step in the loop, written once for the
// Cortex-M4F firmware (ztrack-fw-ecu) and its host build (tests/firmware/ecu_host.cpp):
// plan and time the paper's CC path as ztrack-fw-paper does (scenarios/paper.json,
// generated), then run EcuApp (float, receive checks and supervisor active,
// TrackingController zero-error eps-tracker inside) against the simulated vehicle
// (VehicleNode) and the core's bicycle plant (loop::BicyclePlant, double on the MCU like
// the paper image) through the loopback CAN bus (ztrack_fw/ecu_in_the_loop.hpp), in the
// core's one closed loop (loop::run_closed_loop) with the ECU in the loop as its controller.
//
// The plant runs from the first period: before engagement the ECU commands nothing and
// the vehicle coasts (20 ms at the start speed). The vehicle requests ENGAGE once the ECU
// is READY; the figures cover the scenario's duration from the step that entered TRACKING.
// Optionally the vehicle stops sending POSE frames stop_pose_after_us after engagement:
// the ECU must then leave TRACKING for SAFE_STOP with POSE_TIMEOUT within the DBC timeout
// plus a period or two, and brake the vehicle to standstill.
// Freestanding like the core: no heap, no OS.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/app/control_types.hpp"
#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/can/messages_generated.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack/loop/closed_loop.hpp"
#include "ztrack/status.hpp"
#include "ztrack/vehicle/vehicle_node.hpp"
#include "ztrack_fw/ecu_in_the_loop.hpp"
#include "ztrack_fw/fmt.hpp"
#include "ztrack_fw/paper_loop.hpp"

namespace ztrack_fw {

/// Storage of one ECU-in-the-loop run; Probe: the EcuApp stage probe (instruction counts on the MCU).
template <class S, std::size_t N, class Probe = ztrack::ecu::NoStageProbe>
struct EcuLoopWorkspace {
  using Trajectory = ztrack::trajectory::CcTrajectory<S, N>;
  using Controller = ztrack::app::TrackingController<S, Trajectory>;
  using Ecu = ztrack::ecu::EcuApp<S, Controller, Trajectory, ztrack::app::Measurement<S>, Probe>;
  PaperWorkspace<S, N> paper{};  ///< planner, path, trajectory and the ECU's controller
  Ecu ecu{paper.app};
  ztrack::vehicle::VehicleNode<S> vehicle{};
  EcuInTheLoop<S, Ecu> loop{ecu, vehicle};
};

/// The stale-pose run stops the POSE frames this long after engagement (mid-path, at speed).
constexpr std::int64_t kStalePoseAfterUs = 20000000;

/// Options of one run.
struct EcuLoopOptions {
  std::int64_t stop_pose_after_us{-1};  ///< stop the POSE frames this long after engagement (< 0: never)
  std::int64_t engage_timeout_us{1000000};  ///< fail if the ECU has not engaged by then (the loop runs this much longer)
};

/// A hook that does nothing after each ECU step (host build).
struct NoEcuStepHook {
  void after_step(bool /*counted*/) {}
};

/// What one ECU-in-the-loop run measured (printed by print_ecu_figures).
template <class S>
struct EcuFigures {
  ztrack::Status status{ztrack::Status::NotReady};  ///< Ok, or the first set-up/plant/engagement failure
  std::size_t segments{0};
  S path_length_m{};
  std::int64_t engaged_at_us{-1};       ///< ECU time of the step that entered TRACKING
  std::int64_t steps{0};                ///< ECU steps with the controller run (TRACKING)
  std::int64_t steps_ok{0};
  std::int64_t steps_degraded{0};       ///< OutsideProvenRegion / SpeedTooLowForSteering
  std::int64_t steps_failed{0};
  S final_error_m{};                    ///< ECU tracking error at the last TRACKING step
  S steady_max_error_m{};               ///< max over the last steady window
  S max_error_m{};
  S final_x_m{};
  S final_y_m{};
  S final_psi_rad{};
  S final_v_m_s{};
  ztrack::ecu::SupervisorState final_state{ztrack::ecu::SupervisorState::Init};
  ztrack::ecu::Reason final_reason{ztrack::ecu::Reason::None};
  std::uint32_t rx_rejected{0};         ///< ECU frames that failed a check (0 expected)
  std::uint32_t rx_decode_errors{0};
  std::uint32_t tx_dropped{0};
  std::uint32_t encode_saturations{0};
  std::int64_t fallback_steps{0};       ///< vehicle steps without a fresh ACCEL_CMD while moving
  std::int64_t pose_stopped_at_us{-1};  ///< stale-pose run: first step without POSE frames
  std::int64_t safe_stop_after_us{-1};  ///< ... SAFE_STOP step minus the last step with POSE frames
  ztrack::ecu::SupervisorState stop_state{ztrack::ecu::SupervisorState::Tracking};  ///< state on leaving TRACKING
  ztrack::ecu::Reason stop_reason{ztrack::ecu::Reason::None};  ///< its reason
  bool standstill{false};               ///< |v| <= 0.05 m/s at the end
};

/// The stale-pose expectation: the ECU left TRACKING for SAFE_STOP with POSE_TIMEOUT no later than
/// the DBC's POSE timeout plus two periods after the last POSE frames, and stopped the vehicle.
template <class S>
bool stale_pose_verdict(const EcuFigures<S>& f, std::int64_t period_us) {
  const std::int64_t timeout_us = ztrack::can::gen::PoseXy<S>::kMsg.rx_timeout_us;
  return f.status == ztrack::Status::Ok && f.pose_stopped_at_us >= 0 &&
         f.stop_state == ztrack::ecu::SupervisorState::SafeStop && f.stop_reason == ztrack::ecu::Reason::PoseTimeout &&
         f.safe_stop_after_us > timeout_us && f.safe_stop_after_us <= timeout_us + 2 * period_us && f.standstill;
}

/// ECU parameters of the paper scenario: the vehicle's limits clamped into the DBC ranges of
/// STEERING_CMD / ACCEL_CMD (generated tables), safe-stop deceleration = the vehicle's brake, and a
/// tracking-error trip level admitting the start offset (2 x offset + 2 m, as ztrack-ecu).
template <class S>
ztrack::ecu::EcuConfig<S> paper_ecu_config(const PaperScenario<S>& sc, S start_offset_m) {
  namespace m = ztrack::m;
  using St = ztrack::can::gen::SteeringCmd<S>;
  using Ac = ztrack::can::gen::AccelCmd<S>;
  const ztrack::app::VehicleLimits<S>& v = sc.controller.vehicle;
  ztrack::ecu::EcuConfig<S> c;
  c.period_us = sc.controller.period_us;
  c.limits.max_steer_rad = m::min(v.max_steer_rad, St::kSteerAngleCmd.max);
  c.limits.max_steer_rate_rad_s = m::min(v.max_steer_rate_rad_s, St::kSteerRateCmd.max);
  c.limits.max_accel_m_s2 = m::min(v.max_accel_m_s2, Ac::kAccelReq.max);
  c.limits.min_accel_m_s2 = m::max(-m::max(v.max_accel_m_s2, v.brake_accel_m_s2), Ac::kAccelReq.min);
  c.supervisor.safe_stop_decel_m_s2 = v.brake_accel_m_s2;
  c.tracking_error_limit_m = m::max(ztrack::c<S>(2), ztrack::c<S>(2) * start_offset_m + ztrack::c<S>(2));
  return c;
}

/// Plans, builds, configures and runs the ECU in the loop on `sc` through the core's closed
/// loop (loop::run_closed_loop: the ECU-in-the-loop step is its controller, loop::BicyclePlant
/// in scalar P its plant) for opt.engage_timeout_us + the scenario's duration; the figures
/// cover the scenario's duration from the step that entered TRACKING. hook.after_step(counted)
/// follows every step, counted = TRACKING inside that window.
template <class S, std::size_t N, class Hook, class P, class Probe>
ztrack::Status run_ecu_loop(const PaperScenario<S>& sc, EcuLoopWorkspace<S, N, Probe>& ws, Hook& hook,
                            const EcuLoopOptions& opt, EcuFigures<S>& fig) {
  namespace m = ztrack::m;
  using ztrack::Status;
  using ztrack::ecu::SupervisorState;
  fig = EcuFigures<S>{};

  ztrack::planner::CcLimits<S> limits{};
  limits.kappa_max_per_m = sc.kappa_max_per_m;
  limits.sigma_max_per_m2 = sc.sigma_max_per_m2;
  Status st = ws.paper.planner.configure(limits);
  if (st == Status::Ok) st = ws.paper.planner.plan_waypoints(sc.waypoints, sc.waypoint_count, ws.paper.path);
  if (st == Status::Ok) st = ws.paper.trajectory.build(ws.paper.path, sc.speed_m_s);
  if (st == Status::Ok) st = ws.paper.app.configure(sc.controller);
  const S dx = sc.start.x_m - sc.waypoints[0].x_m;
  const S dy = sc.start.y_m - sc.waypoints[0].y_m;
  if (st == Status::Ok) st = ws.ecu.configure(paper_ecu_config(sc, m::sqrt(dx * dx + dy * dy)));
  if (st == Status::Ok) st = ws.ecu.load_trajectory(ws.paper.trajectory, 0);
  if (st == Status::Ok) st = ws.vehicle.configure(ztrack::vehicle::VehicleNodeConfig<S>{});
  ztrack::loop::BicyclePlant<P> plant{};
  if (st == Status::Ok) st = plant.configure(plant_params_as<P>(sc.plant));
  if (st != Status::Ok || sc.duration_us <= 0 || opt.engage_timeout_us < 0) {
    fig.status = st != Status::Ok ? st : Status::InvalidArgument;
    return fig.status;
  }
  fig.segments = ws.paper.path.size();
  fig.path_length_m = ws.paper.trajectory.length_m();
  ztrack::loop::BicyclePlantState<P> x0{};
  x0.x_m = static_cast<P>(sc.start.x_m);
  x0.y_m = static_cast<P>(sc.start.y_m);
  x0.psi_rad = static_cast<P>(sc.start.psi_rad);
  x0.v_m_s = static_cast<P>(sc.start.v_m_s);
  x0.steer_rad = static_cast<P>(sc.start.steer_rad);
  plant.reset(x0);

  const std::int64_t T_us = sc.controller.period_us;
  const ztrack::loop::LoopTiming timing{0, T_us, (opt.engage_timeout_us + sc.duration_us + T_us - 1) / T_us};
  bool left_tracking = false;
  std::int64_t t_last_pose_us = -1;
  // Sensor: the exact plant state; it also decides, per period, whether the vehicle sends POSE.
  const auto sensor = [&](const ztrack::loop::BicyclePlantState<P>& x) { return ztrack::loop::exact_measurement<S>(x); };
  struct PoseSwitch {
    EcuLoopWorkspace<S, N, Probe>* ws;
    const EcuLoopOptions* opt;
    EcuFigures<S>* fig;
    std::int64_t* t_last_pose_us;
    /// The ECU-in-the-loop step, with the POSE frames stopped opt.stop_pose_after_us after engagement.
    EcuLoopOutput<S> step(std::int64_t t_us, const ztrack::app::Measurement<S>& meas) {
      const bool stop = fig->engaged_at_us >= 0 && opt->stop_pose_after_us >= 0 &&
                        t_us - fig->engaged_at_us >= opt->stop_pose_after_us;
      if (stop && fig->pose_stopped_at_us < 0) fig->pose_stopped_at_us = t_us;
      if (!stop) *t_last_pose_us = t_us;
      ws->loop.set_pose_publication(!stop);
      return ws->loop.step(t_us, meas);
    }
  } controller{&ws, &opt, &fig, &t_last_pose_us};
  const auto figures = [&](std::int64_t, std::int64_t t_us, const ztrack::loop::BicyclePlantState<P>& x,
                           const EcuLoopOutput<S>& out) {
    const bool tracking = out.state == SupervisorState::Tracking;
    if (fig.engaged_at_us < 0 && tracking) fig.engaged_at_us = t_us;
    const bool in_window = fig.engaged_at_us >= 0 && t_us - fig.engaged_at_us < sc.duration_us;
    hook.after_step(in_window && tracking && !left_tracking);
    if (fig.engaged_at_us >= 0 && t_us - fig.engaged_at_us == sc.duration_us) {
      fig.final_x_m = static_cast<S>(x.x_m);  // the state after the scenario's duration of tracking
      fig.final_y_m = static_cast<S>(x.y_m);
      fig.final_psi_rad = static_cast<S>(m::wrap_pi<P>(x.psi_rad));
      fig.final_v_m_s = static_cast<S>(x.v_m_s);
      fig.standstill = x.v_m_s <= P(0.05);
      fig.final_state = out.state;
      fig.final_reason = ws.ecu.reason();
    }
    if (!in_window) return;
    if (tracking && !left_tracking) {
      ++fig.steps;
      if (out.status == Status::Ok) {
        ++fig.steps_ok;
      } else if (out.status == Status::OutsideProvenRegion || out.status == Status::SpeedTooLowForSteering) {
        ++fig.steps_degraded;
      } else {
        ++fig.steps_failed;
      }
      const S err = out.diag.error_m;
      fig.final_error_m = err;
      fig.max_error_m = m::max(fig.max_error_m, err);
      if (t_us - fig.engaged_at_us >= sc.duration_us - sc.steady_window_us) {
        fig.steady_max_error_m = m::max(fig.steady_max_error_m, err);
      }
    } else if (!left_tracking) {
      left_tracking = true;
      fig.stop_state = out.state;
      fig.stop_reason = ws.ecu.reason();
      if (fig.pose_stopped_at_us >= 0 && out.state == SupervisorState::SafeStop) {
        fig.safe_stop_after_us = t_us - t_last_pose_us;
      }
    }
    if (out.fallback_braking && x.v_m_s > P(0.05)) ++fig.fallback_steps;
  };
  st = ztrack::loop::run_closed_loop(timing, controller, plant, sensor, figures);
  if (st != Status::Ok) {
    fig.status = st;
    return fig.status;
  }
  if (fig.engaged_at_us < 0 || timing.steps * T_us < fig.engaged_at_us + sc.duration_us + T_us) {
    fig.status = Status::NotReady;  // the ECU did not engage in time
    return fig.status;
  }
  const auto& d = ws.ecu.diagnostics();
  fig.rx_rejected = d.rx_rejected;
  fig.rx_decode_errors = d.rx_decode_errors;
  fig.tx_dropped = d.tx_dropped;
  fig.encode_saturations = d.encode_saturations;
  fig.status = Status::Ok;
  return fig.status;
}

/// Writes the figures as "key=value" lines through sink(const char* line) (the same text on the
/// MCU and the host; compared by platform/cortex-m/compare_figures.py).
template <class S, class Sink>
void print_ecu_figures(const EcuFigures<S>& f, Sink&& sink) {
  KeyValueLines<Sink> out(sink);
  out.text("status", ztrack::to_string(f.status));
  out.integer("segments", static_cast<std::int64_t>(f.segments));
  out.decimal("path_length_m", f.path_length_m);
  out.integer("engaged_at_us", f.engaged_at_us);
  out.integer("steps", f.steps);
  out.integer("steps_ok", f.steps_ok);
  out.integer("steps_degraded", f.steps_degraded);
  out.integer("steps_failed", f.steps_failed);
  out.decimal("final_error_m", f.final_error_m);
  out.decimal("steady_max_error_m", f.steady_max_error_m);
  out.decimal("max_error_m", f.max_error_m);
  out.decimal("final_x_m", f.final_x_m);
  out.decimal("final_y_m", f.final_y_m);
  out.decimal("final_psi_rad", f.final_psi_rad);
  out.decimal("final_v_m_s", f.final_v_m_s);
  out.text("final_state", ztrack::ecu::to_string(f.final_state));
  out.text("final_reason", ztrack::ecu::to_string(f.final_reason));
  out.integer("rx_rejected", f.rx_rejected);
  out.integer("rx_decode_errors", f.rx_decode_errors);
  out.integer("tx_dropped", f.tx_dropped);
  out.integer("encode_saturations", f.encode_saturations);
  out.integer("fallback_steps", f.fallback_steps);
  out.integer("pose_stopped_at_us", f.pose_stopped_at_us);
  out.integer("safe_stop_after_us", f.safe_stop_after_us);
  out.text("stop_state", ztrack::ecu::to_string(f.stop_state));
  out.text("stop_reason", ztrack::ecu::to_string(f.stop_reason));
  out.integer("standstill", f.standstill ? 1 : 0);
}

}  // namespace ztrack_fw
