// The paper's closed loop, written once for the Cortex-M4F firmware (ztrack-fw-paper)
// and its host build (tests/firmware/): plan the CC-Dubins path through the paper's
// waypoints, time it at constant speed (sec:CCPath-Tracking), and run the ECU's
// product controller (app::TrackingController, zero-error eps-tracker with the bicycle mapping,
// thm:eps-path-tracking, eq:bicycle-angular-accel) at 100 Hz against a kinematic
// bicycle plant (eq:ackermann_dynamic_state_equations) integrated by RK4 sub-steps.
//
// Freestanding like the core: no heap, no OS, no exceptions; the caller owns the
// workspace (static storage on the MCU) and gets a hook around every control step
// (the firmware counts instructions there, the host does nothing).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/app/control_types.hpp"
#include "ztrack/math/pose.hpp"
#include "ztrack/math/scalar.hpp"
#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/segment.hpp"
#include "ztrack/status.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"
#include "ztrack_fw/fmt.hpp"

namespace ztrack_fw {

/// Segment capacity of the firmware's path and trajectory (flash/RAM budget: 64 segments).
constexpr std::size_t kPaperSegments = 64;

/// The paper's scenario (scenarios/paper.json of the simulator): waypoints, CC limits,
/// speed, eps, gains, vehicle, initial state, duration and rates.
template <class S>
struct PaperScenario {
  ztrack::Pose2<S> waypoints[3];
  S kappa_max_per_m;         ///< CC limit kappa_max (NOTES erratum 5)
  S sigma_max_per_m2;        ///< CC sharpness per arc length (NOTES erratum 3)
  S speed_m_s;               ///< constant reference speed v (eq:trajectory_spacing)
  ztrack::app::EpsGains<S> eps;
  ztrack::app::VehicleLimits<S> vehicle;
  ztrack::Pose2<S> start_pose;  ///< initial rear-axle pose of the plant
  S start_v_m_s;                ///< initial speed of the plant
  std::int64_t duration_us;     ///< closed-loop run length
  std::int64_t period_us;       ///< control period T
  int plant_substeps;           ///< RK4 sub-steps of the plant per control period
  std::int64_t steady_window_us;  ///< "steady state": the last this-many microseconds
};

/// The paper's scenario: waypoints [0,0,0], [30,5,5pi/4], [50,0,pi/4], kappa_max 0.2 1/m,
/// sigma_max 0.05 1/m^2, v 5 m/s, eps 5 m, wheelbase 2.5 m, start (-5, -8, 0.3) at 1 m/s,
/// 60 s (paper.json duration_s) at 100 Hz, plant RK4 at 1 kHz, steady state = last 5 s.
template <class S>
PaperScenario<S> paper_scenario() {
  using ztrack::c;
  PaperScenario<S> s{};
  s.waypoints[0] = ztrack::Pose2<S>{c<S>(0), c<S>(0), c<S>(0)};
  s.waypoints[1] = ztrack::Pose2<S>{c<S>(30), c<S>(5), c<S>(1.25) * ztrack::m::pi<S>()};
  s.waypoints[2] = ztrack::Pose2<S>{c<S>(50), c<S>(0), c<S>(0.25) * ztrack::m::pi<S>()};
  s.kappa_max_per_m = c<S>(0.2);
  s.sigma_max_per_m2 = c<S>(0.05);
  s.speed_m_s = c<S>(5);
  s.eps = ztrack::app::EpsGains<S>{};
  s.eps.eps_m = c<S>(5);
  s.vehicle = ztrack::app::VehicleLimits<S>{};
  s.vehicle.wheelbase_m = c<S>(2.5);
  s.start_pose = ztrack::Pose2<S>{c<S>(-5), c<S>(-8), c<S>(0.3)};
  s.start_v_m_s = c<S>(1);
  s.duration_us = 60000000;
  s.period_us = 10000;
  s.plant_substeps = 10;
  s.steady_window_us = 5000000;
  return s;
}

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

/// Plans, builds the trajectory, and runs the closed loop of `sc`; hook.before_step() and
/// hook.after_step() bracket every TrackingController::step (thm:eps-path-tracking in closed loop).
/// P is the plant's scalar (default S): the host also runs a float controller against a
/// double plant to tell the controller's float error from the plant's.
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
  if (st == Status::Ok) st = ws.planner.plan_waypoints(sc.waypoints, 3, ws.path);
  if (st == Status::Ok) st = ws.trajectory.build(ws.path, sc.speed_m_s);
  if (st != Status::Ok) {
    fig.status = st;
    return st;
  }
  fig.segments = ws.path.size();
  fig.path_length_m = ws.trajectory.length_m();
  fig.trajectory_duration_s = ws.trajectory.duration_s();

  ztrack::app::ControllerParams<S> p{};
  p.controller = ztrack::app::ControllerType::ZeroErrorEps;
  p.period_us = sc.period_us;
  p.eps = sc.eps;
  p.vehicle = sc.vehicle;
  st = ws.app.configure(p);
  if (st == Status::Ok) st = ws.app.start(ws.trajectory, 0);
  if (st != Status::Ok || sc.plant_substeps < 1 || sc.duration_us <= 0) {
    fig.status = st != Status::Ok ? st : Status::InvalidArgument;
    return fig.status;
  }

  using Idx = ztrack::model::BicycleIndex;
  ztrack::model::BicycleStateVec<P> x;
  x << static_cast<P>(sc.start_pose.x_m), static_cast<P>(sc.start_pose.y_m),
      static_cast<P>(sc.start_pose.psi_rad), static_cast<P>(sc.start_v_m_s), P(0);
  const P h_s = static_cast<P>(sc.period_us) * ztrack::c<P>(1e-6) / static_cast<P>(sc.plant_substeps);
  const P max_steer = static_cast<P>(sc.vehicle.max_steer_rad);
  const std::int64_t steady_from_us = sc.duration_us - sc.steady_window_us;
  ztrack::model::BicycleModel<P> plant{};
  plant.wheelbase_m = static_cast<P>(sc.vehicle.wheelbase_m);

  for (std::int64_t t_us = 0; t_us < sc.duration_us; t_us += sc.period_us) {
    ztrack::app::Measurement<S> meas{};
    meas.x_m = static_cast<S>(x(Idx::x_m));
    meas.y_m = static_cast<S>(x(Idx::y_m));
    meas.psi_rad = static_cast<S>(x(Idx::psi_rad));
    meas.v_m_s = static_cast<S>(x(Idx::v_m_s));
    meas.steer_rad = static_cast<S>(x(Idx::phi_rad));

    hook.before_step();
    const ztrack::app::ControllerOutput<S> out = ws.app.step(t_us, meas);
    hook.after_step();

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

    // Plant: held (a, xi) over the period, RK4 sub-steps, steering angle kept in its limits.
    plant.a_m_s2 = static_cast<P>(out.cmd.accel_m_s2);
    plant.xi_rad_s = static_cast<P>(out.cmd.steer_rate_rad_s);
    for (int i = 0; i < sc.plant_substeps; ++i) {
      x = ztrack::model::rk4_step<P, Idx::size>(plant, x, h_s);
      x(Idx::phi_rad) = m::clamp<P>(x(Idx::phi_rad), -max_steer, max_steer);
    }
    if (!(m::isfinite(x(Idx::x_m)) && m::isfinite(x(Idx::y_m)) && m::isfinite(x(Idx::psi_rad)) &&
          m::isfinite(x(Idx::v_m_s)))) {
      fig.status = Status::NotFinite;
      return fig.status;
    }
  }
  fig.final_x_m = static_cast<S>(x(Idx::x_m));
  fig.final_y_m = static_cast<S>(x(Idx::y_m));
  fig.final_psi_rad = static_cast<S>(m::wrap_pi<P>(x(Idx::psi_rad)));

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
void print_figures(const PaperFigures<S>& f, Sink&& sink) {
  TextBuffer<96> t;
  auto line_s = [&](const char* key, const char* v) { t.clear(); t.str(key).ch('=').str(v).ch('\n'); sink(t.c_str()); };
  auto line_i = [&](const char* key, std::int64_t v) { t.clear(); t.str(key).ch('=').i64(v).ch('\n'); sink(t.c_str()); };
  auto line_f = [&](const char* key, S v) { t.clear(); t.str(key).ch('=').fixed(v, 6).ch('\n'); sink(t.c_str()); };
  line_s("status", ztrack::to_string(f.status));
  line_i("segments", static_cast<std::int64_t>(f.segments));
  line_f("path_length_m", f.path_length_m);
  line_f("trajectory_duration_s", f.trajectory_duration_s);
  line_i("steps", f.steps);
  line_i("steps_ok", f.steps_ok);
  line_i("steps_degraded", f.steps_degraded);
  line_i("steps_failed", f.steps_failed);
  line_s("first_failure", ztrack::to_string(f.first_failure));
  line_f("final_error_m", f.final_error_m);
  line_f("steady_max_error_m", f.steady_max_error_m);
  line_f("max_error_m", f.max_error_m);
  line_f("final_x_m", f.final_x_m);
  line_f("final_y_m", f.final_y_m);
  line_f("final_psi_rad", f.final_psi_rad);
  line_s("nan_input_status", ztrack::to_string(f.nan_input_status));
  line_i("nan_input_command_finite", f.nan_input_command_finite ? 1 : 0);
}

}  // namespace ztrack_fw
