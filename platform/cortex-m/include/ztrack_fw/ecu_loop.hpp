// The paper scenario with the whole ECU step in the loop, written once for the
// Cortex-M4F firmware (ztrack-fw-ecu) and its host build (tests/firmware/ecu_host.cpp):
// plan and time the paper's CC path as ztrack-fw-paper does, then run EcuApp (float,
// receive checks and supervisor active, ControlApp zero-error eps-tracker inside)
// against the simulated vehicle (VehicleNode) and the kinematic bicycle plant
// (eq:ackermann_dynamic_state_equations, RK4 sub-steps, double on the MCU like the paper
// image) through the loopback CAN bus (ztrack_fw/ecu_in_the_loop.hpp).
//
// The plant is held at its initial state until the ECU reports TRACKING (the simulated
// world starts at engagement, as the host's CAN vehicle does); the run then lasts the
// scenario's duration. Optionally the vehicle stops sending POSE frames after
// stop_pose_after_us of tracking: the ECU must then leave TRACKING for SAFE_STOP with
// POSE_TIMEOUT within the DBC timeout plus a period or two, and brake to standstill.
// Freestanding like the core: no heap, no OS.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/app/control_app.hpp"
#include "ztrack/app/control_types.hpp"
#include "ztrack/can/messages_generated.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/rk4.hpp"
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
  using Controller = ztrack::app::ControlApp<S, Trajectory>;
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
  std::int64_t engage_timeout_us{2000000};  ///< fail if the ECU has not engaged by then
  std::int64_t settle_us{5000000};          ///< after a SAFE_STOP, run this long at most (to standstill)
};

/// A hook that does nothing around each ECU step (host build).
struct NoEcuStepHook {
  void before_step() {}
  void after_step(bool /*tracking*/) {}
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
  ztrack::ecu::EcuConfig<S> c;
  c.period_us = sc.period_us;
  c.limits.max_steer_rad = m::min(sc.vehicle.max_steer_rad, St::kSteerAngleCmd.max);
  c.limits.max_steer_rate_rad_s = m::min(sc.vehicle.max_steer_rate_rad_s, St::kSteerRateCmd.max);
  c.limits.max_accel_m_s2 = m::min(sc.vehicle.max_accel_m_s2, Ac::kAccelReq.max);
  c.limits.min_accel_m_s2 = m::max(-m::max(sc.vehicle.max_accel_m_s2, sc.vehicle.brake_accel_m_s2), Ac::kAccelReq.min);
  c.supervisor.safe_stop_decel_m_s2 = sc.vehicle.brake_accel_m_s2;
  c.tracking_error_limit_m = m::max(ztrack::c<S>(2), ztrack::c<S>(2) * start_offset_m + ztrack::c<S>(2));
  return c;
}

/// Plans, builds, configures and runs the ECU in the loop on `sc`; hook.before_step() and
/// hook.after_step(tracking) bracket every ECU-in-the-loop step. P: the plant's scalar.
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
  if (st == Status::Ok) st = ws.paper.planner.plan_waypoints(sc.waypoints, 3, ws.paper.path);
  if (st == Status::Ok) st = ws.paper.trajectory.build(ws.paper.path, sc.speed_m_s);
  ztrack::app::ControlAppParams<S> p{};
  p.controller = ztrack::app::ControllerType::ZeroErrorEps;
  p.period_us = sc.period_us;
  p.eps = sc.eps;
  p.vehicle = sc.vehicle;
  if (st == Status::Ok) st = ws.paper.app.configure(p);
  const S dx = sc.start_pose.x_m - sc.waypoints[0].x_m;
  const S dy = sc.start_pose.y_m - sc.waypoints[0].y_m;
  if (st == Status::Ok) st = ws.ecu.configure(paper_ecu_config(sc, m::sqrt(dx * dx + dy * dy)));
  if (st == Status::Ok) st = ws.ecu.load_trajectory(ws.paper.trajectory, 0);
  if (st == Status::Ok) st = ws.vehicle.configure(ztrack::vehicle::VehicleNodeConfig<S>{});
  if (st != Status::Ok || sc.plant_substeps < 1 || sc.duration_us <= 0) {
    fig.status = st != Status::Ok ? st : Status::InvalidArgument;
    return fig.status;
  }
  fig.segments = ws.paper.path.size();
  fig.path_length_m = ws.paper.trajectory.length_m();

  using Idx = ztrack::model::BicycleIndex;
  ztrack::model::BicycleStateVec<P> x;
  x << static_cast<P>(sc.start_pose.x_m), static_cast<P>(sc.start_pose.y_m),
      static_cast<P>(sc.start_pose.psi_rad), static_cast<P>(sc.start_v_m_s), P(0);
  const P h_s = static_cast<P>(sc.period_us) * ztrack::c<P>(1e-6) / static_cast<P>(sc.plant_substeps);
  const P max_steer = static_cast<P>(sc.vehicle.max_steer_rad);
  ztrack::model::BicycleModel<P> plant{};
  plant.wheelbase_m = static_cast<P>(sc.vehicle.wheelbase_m);

  bool engaged = false;
  bool left_tracking = false;
  std::int64_t t_left_us = 0;
  std::int64_t t_last_pose_us = -1;
  for (std::int64_t t_us = 0;; t_us += sc.period_us) {
    if (!engaged && t_us > opt.engage_timeout_us) {
      fig.status = Status::NotReady;  // the ECU never engaged
      return fig.status;
    }
    const bool stop_pose = engaged && opt.stop_pose_after_us >= 0 && t_us - fig.engaged_at_us >= opt.stop_pose_after_us;
    if (stop_pose && fig.pose_stopped_at_us < 0) fig.pose_stopped_at_us = t_us;
    ws.loop.set_pose_publication(!stop_pose);
    if (!stop_pose) t_last_pose_us = t_us;

    ztrack::app::Measurement<S> meas{};
    meas.x_m = static_cast<S>(x(Idx::x_m));
    meas.y_m = static_cast<S>(x(Idx::y_m));
    meas.psi_rad = static_cast<S>(x(Idx::psi_rad));
    meas.v_m_s = static_cast<S>(x(Idx::v_m_s));
    meas.steer_rad = static_cast<S>(x(Idx::phi_rad));

    hook.before_step();
    const EcuLoopOutput<S> out = ws.loop.step(t_us, meas);
    const bool tracking = out.state == SupervisorState::Tracking;
    hook.after_step(tracking);

    if (!engaged && tracking) {
      engaged = true;
      fig.engaged_at_us = t_us;
    }
    if (!engaged) continue;  // the world starts at engagement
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
      t_left_us = t_us;
      fig.stop_state = out.state;
      fig.stop_reason = ws.ecu.reason();
      if (fig.pose_stopped_at_us >= 0 && out.state == SupervisorState::SafeStop) {
        fig.safe_stop_after_us = t_us - t_last_pose_us;
      }
    }
    if (out.fallback_braking && x(Idx::v_m_s) > P(0.05)) ++fig.fallback_steps;

    plant.a_m_s2 = static_cast<P>(out.cmd.accel_m_s2);
    plant.xi_rad_s = static_cast<P>(out.cmd.steer_rate_rad_s);
    for (int i = 0; i < sc.plant_substeps; ++i) {
      x = ztrack::model::rk4_step<P, Idx::size>(plant, x, h_s);
      x(Idx::phi_rad) = m::clamp<P>(x(Idx::phi_rad), -max_steer, max_steer);
      if (x(Idx::v_m_s) < P(0) && plant.a_m_s2 <= P(0)) x(Idx::v_m_s) = P(0);  // brakes do not reverse
    }
    if (!(m::isfinite(x(Idx::x_m)) && m::isfinite(x(Idx::y_m)) && m::isfinite(x(Idx::psi_rad)) &&
          m::isfinite(x(Idx::v_m_s)))) {
      fig.status = Status::NotFinite;
      return fig.status;
    }
    const std::int64_t next_us = t_us + sc.period_us;
    if (!left_tracking && next_us - fig.engaged_at_us >= sc.duration_us) break;
    if (left_tracking && (next_us - t_left_us >= opt.settle_us ||
                          (x(Idx::v_m_s) <= P(0.05) && ws.ecu.state() != SupervisorState::SafeStop))) {
      break;
    }
  }
  fig.final_x_m = static_cast<S>(x(Idx::x_m));
  fig.final_y_m = static_cast<S>(x(Idx::y_m));
  fig.final_psi_rad = static_cast<S>(m::wrap_pi<P>(x(Idx::psi_rad)));
  fig.final_v_m_s = static_cast<S>(x(Idx::v_m_s));
  fig.standstill = x(Idx::v_m_s) <= P(0.05);
  fig.final_state = ws.ecu.state();
  fig.final_reason = ws.ecu.reason();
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
  TextBuffer<96> t;
  auto line_s = [&](const char* key, const char* v) { t.clear(); t.str(key).ch('=').str(v).ch('\n'); sink(t.c_str()); };
  auto line_i = [&](const char* key, std::int64_t v) { t.clear(); t.str(key).ch('=').i64(v).ch('\n'); sink(t.c_str()); };
  auto line_f = [&](const char* key, S v) { t.clear(); t.str(key).ch('=').fixed(v, 6).ch('\n'); sink(t.c_str()); };
  line_s("status", ztrack::to_string(f.status));
  line_i("segments", static_cast<std::int64_t>(f.segments));
  line_f("path_length_m", f.path_length_m);
  line_i("engaged_at_us", f.engaged_at_us);
  line_i("steps", f.steps);
  line_i("steps_ok", f.steps_ok);
  line_i("steps_degraded", f.steps_degraded);
  line_i("steps_failed", f.steps_failed);
  line_f("final_error_m", f.final_error_m);
  line_f("steady_max_error_m", f.steady_max_error_m);
  line_f("max_error_m", f.max_error_m);
  line_f("final_x_m", f.final_x_m);
  line_f("final_y_m", f.final_y_m);
  line_f("final_psi_rad", f.final_psi_rad);
  line_f("final_v_m_s", f.final_v_m_s);
  line_s("final_state", ztrack::ecu::to_string(f.final_state));
  line_s("final_reason", ztrack::ecu::to_string(f.final_reason));
  line_i("rx_rejected", f.rx_rejected);
  line_i("rx_decode_errors", f.rx_decode_errors);
  line_i("tx_dropped", f.tx_dropped);
  line_i("encode_saturations", f.encode_saturations);
  line_i("fallback_steps", f.fallback_steps);
  line_i("pose_stopped_at_us", f.pose_stopped_at_us);
  line_i("safe_stop_after_us", f.safe_stop_after_us);
  line_s("stop_state", ztrack::ecu::to_string(f.stop_state));
  line_s("stop_reason", ztrack::ecu::to_string(f.stop_reason));
  line_i("standstill", f.standstill ? 1 : 0);
}

}  // namespace ztrack_fw
