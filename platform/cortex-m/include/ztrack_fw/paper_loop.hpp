// The paper's closed loop for the Cortex-M4F firmware (ztrack-fw-paper) and its host
// build (tests/firmware/): plan the CC-Dubins path through the scenario's waypoints, time
// it at constant speed (sec:CCPath-Tracking), and run the ECU's product controller
// (app::TrackingController, zero-error eps-tracker with the bicycle mapping,
// thm:eps-path-tracking, eq:bicycle-angular-accel) through the core's one closed loop
// (loop::run_closed_loop) against its bicycle plant (loop::BicyclePlant,
// eq:ackermann_dynamic_state_equations, RK4 sub-steps) -- the same loop and plant as
// ztrack-sim. The scenario is scenarios/paper.json, generated into
// paper_scenario_generated.hpp.
//
// Freestanding like the core: no heap, no OS, no exceptions; the caller owns the
// workspace (static storage on the MCU) and gets a hook around every control step
// (the firmware counts instructions there, the host does nothing).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/app/control_types.hpp"
#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack/loop/closed_loop.hpp"
#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/status.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"
#include "ztrack_fw/fmt.hpp"
#include "ztrack_fw/paper_scenario.hpp"
#include "ztrack_fw/paper_scenario_generated.hpp"

namespace ztrack_fw {

/// Segment capacity of the firmware's path and trajectory (flash/RAM budget: 64 segments).
constexpr std::size_t kPaperSegments = 64;

/// What one run of the paper loop measured (printed by print_figures).
template <class S>
struct PaperFigures {
  ztrack::Status status{ztrack::Status::NotReady};  ///< Ok, or the first set-up/plant failure
  std::size_t segments{0};            ///< segments of the planned CC path
  S path_length_m{};                  ///< its length
  S trajectory_duration_s{};          ///< its duration at speed v
  std::int64_t steps{0};              ///< control steps run
  std::int64_t steps_ok{0};           ///< steps whose command had Status::Ok
  std::int64_t steps_degraded{0};     ///< OutsideProvenRegion / SpeedTooLowForSteering (valid command)
  std::int64_t steps_failed{0};       ///< any other status (safe command)
  ztrack::Status first_failure{ztrack::Status::Ok};  ///< status of the first failed step
  S final_error_m{};                  ///< |x - x_r| at the last step
  S steady_max_error_m{};             ///< max |x - x_r| over the last steady_window
  S max_error_m{};                    ///< max |x - x_r| over the whole run
  S final_x_m{};                      ///< plant state at the end
  S final_y_m{};
  S final_psi_rad{};
  ztrack::Status nan_input_status{ztrack::Status::NotReady};  ///< a step with a NaN measurement
  bool nan_input_command_finite{false};  ///< ... still commands finite values (the safe command)
};

/// Storage of one run (about 5 KiB for float and 64 segments); static on the MCU.
template <class S, std::size_t N>
struct PaperWorkspace {
  ztrack::planner::CcPlanner<S> planner{};
  ztrack::planner::CcPath<S, N> path{};
  ztrack::trajectory::CcTrajectory<S, N> trajectory{};
  ztrack::app::TrackingController<S, ztrack::trajectory::CcTrajectory<S, N>> app{};
};

/// A hook that does nothing around each control step (host build).
struct NoStepHook {
  void before_step() {}
  void after_step() {}
};

/// The scenario's plant parameters in the plant's scalar P.
template <class P, class S>
ztrack::loop::BicyclePlantParams<P> plant_params_as(const ztrack::loop::BicyclePlantParams<S>& s) {
  ztrack::loop::BicyclePlantParams<P> p;
  p.wheelbase_m = static_cast<P>(s.wheelbase_m);
  p.max_steer_rad = static_cast<P>(s.max_steer_rad);
  p.max_steer_rate_rad_s = static_cast<P>(s.max_steer_rate_rad_s);
  p.max_accel_m_s2 = static_cast<P>(s.max_accel_m_s2);
  p.tau_steer_s = static_cast<P>(s.tau_steer_s);
  p.tau_accel_s = static_cast<P>(s.tau_accel_s);
  p.substeps = s.substeps;
  return p;
}

/// Plans, builds the trajectory, and runs the closed loop of `sc` (loop::run_closed_loop,
/// ceil(duration / T) periods); hook.before_step() and hook.after_step() bracket every
/// TrackingController::step (thm:eps-path-tracking in closed loop). P is the plant's
/// scalar (default S): the host also runs a float controller against a double plant to
/// tell the controller's float error from the plant's.
template <class S, std::size_t N, class Hook, class P = S>
ztrack::Status run_paper_loop(const PaperScenario<S>& sc, PaperWorkspace<S, N>& ws, Hook& hook,
                              PaperFigures<S>& fig) {
  namespace m = ztrack::m;
  using ztrack::Status;
  fig = PaperFigures<S>{};

  ztrack::planner::CcLimits<S> limits{};
  limits.kappa_max_per_m = sc.kappa_max_per_m;
  limits.sigma_max_per_m2 = sc.sigma_max_per_m2;
  Status st = ws.planner.configure(limits);
  if (st == Status::Ok) st = ws.planner.plan_waypoints(sc.waypoints, sc.waypoint_count, ws.path);
  if (st == Status::Ok) st = ws.trajectory.build(ws.path, sc.speed_m_s);
  if (st != Status::Ok) {
    fig.status = st;
    return st;
  }
  fig.segments = ws.path.size();
  fig.path_length_m = ws.trajectory.length_m();
  fig.trajectory_duration_s = ws.trajectory.duration_s();

  st = ws.app.configure(sc.controller);
  if (st == Status::Ok) st = ws.app.start(ws.trajectory, 0);
  ztrack::loop::BicyclePlant<P> plant{};
  if (st == Status::Ok) st = plant.configure(plant_params_as<P>(sc.plant));
  if (st != Status::Ok || sc.duration_us <= 0) {
    fig.status = st != Status::Ok ? st : Status::InvalidArgument;
    return fig.status;
  }
  ztrack::loop::BicyclePlantState<P> x0{};
  x0.x_m = static_cast<P>(sc.start.x_m);
  x0.y_m = static_cast<P>(sc.start.y_m);
  x0.psi_rad = static_cast<P>(sc.start.psi_rad);
  x0.v_m_s = static_cast<P>(sc.start.v_m_s);
  x0.steer_rad = static_cast<P>(sc.start.steer_rad);
  plant.reset(x0);

  const std::int64_t T_us = ws.app.period_us();
  const ztrack::loop::LoopTiming timing{0, T_us, (sc.duration_us + T_us - 1) / T_us};
  const std::int64_t steady_from_us = sc.duration_us - sc.steady_window_us;
  using Ctl = ztrack::app::TrackingController<S, ztrack::trajectory::CcTrajectory<S, N>>;
  ztrack::loop::BracketedController<Ctl, Hook> counted(ws.app, hook);
  const auto sensor = [](const ztrack::loop::BicyclePlantState<P>& x) {
    return ztrack::loop::exact_measurement<S>(x);
  };
  const auto figures = [&](std::int64_t, std::int64_t t_us, const ztrack::loop::BicyclePlantState<P>&,
                           const ztrack::app::ControllerOutput<S>& out) {
    ++fig.steps;
    if (out.status == Status::Ok) {
      ++fig.steps_ok;
    } else if (out.status == Status::OutsideProvenRegion || out.status == Status::SpeedTooLowForSteering) {
      ++fig.steps_degraded;
    } else {
      if (fig.steps_failed == 0) fig.first_failure = out.status;
      ++fig.steps_failed;
    }
    const S err = out.diag.error_m;
    fig.final_error_m = err;
    fig.max_error_m = m::max(fig.max_error_m, err);
    if (t_us >= steady_from_us) fig.steady_max_error_m = m::max(fig.steady_max_error_m, err);
  };
  st = ztrack::loop::run_closed_loop(timing, counted, plant, sensor, figures);
  if (st != Status::Ok) {
    fig.status = st;
    return fig.status;
  }
  fig.final_x_m = static_cast<S>(plant.state().x_m);
  fig.final_y_m = static_cast<S>(plant.state().y_m);
  fig.final_psi_rad = static_cast<S>(m::wrap_pi<P>(plant.state().psi_rad));

  // Bad input on the target too: a NaN position must give a Status and a finite command.
  ztrack::app::Measurement<S> bad{};
  bad.x_m = m::sqrt(S(-1));
  bad.y_m = fig.final_y_m;
  bad.psi_rad = fig.final_psi_rad;
  bad.v_m_s = sc.speed_m_s;
  const ztrack::app::ControllerOutput<S> bo = ws.app.step(sc.duration_us, bad);
  fig.nan_input_status = bo.status;
  fig.nan_input_command_finite = m::isfinite(bo.cmd.accel_m_s2) && m::isfinite(bo.cmd.steer_rad) &&
                                 m::isfinite(bo.cmd.steer_rate_rad_s);
  fig.status = Status::Ok;
  return fig.status;
}

/// Writes the figures as "key=value" lines through sink(const char* line) (no printf;
/// identical text on the MCU and the host; compared by platform/cortex-m/compare_figures.py).
template <class S, class Sink>
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("Os")))  // the report, not the loop: compiled for size (flash budget)
#endif
void print_figures(const PaperFigures<S>& f, Sink&& sink) {
  KeyValueLines<Sink> out(sink);
  out.text("status", ztrack::to_string(f.status));
  out.integer("segments", static_cast<std::int64_t>(f.segments));
  out.decimal("path_length_m", f.path_length_m);
  out.decimal("trajectory_duration_s", f.trajectory_duration_s);
  out.integer("steps", f.steps);
  out.integer("steps_ok", f.steps_ok);
  out.integer("steps_degraded", f.steps_degraded);
  out.integer("steps_failed", f.steps_failed);
  out.text("first_failure", ztrack::to_string(f.first_failure));
  out.decimal("final_error_m", f.final_error_m);
  out.decimal("steady_max_error_m", f.steady_max_error_m);
  out.decimal("max_error_m", f.max_error_m);
  out.decimal("final_x_m", f.final_x_m);
  out.decimal("final_y_m", f.final_y_m);
  out.decimal("final_psi_rad", f.final_psi_rad);
  out.text("nan_input_status", ztrack::to_string(f.nan_input_status));
  out.integer("nan_input_command_finite", f.nan_input_command_finite ? 1 : 0);
}

}  // namespace ztrack_fw
