// In-process closed loop: the scenario's controller at its rate, plant between steps.
#include "ztrack/sim/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "ztrack/app/tracking_controller_instances.hpp"
#include "ztrack/eval/any_controller.hpp"
#include "ztrack/loop/closed_loop.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_clothoid.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/sim/plant.hpp"
#include "ztrack/sim/reference_build.hpp"

namespace ztrack {
namespace sim {

void summarise(const std::vector<LogRow>& rows, double path_end_s, Summary& sum) {
  if (rows.empty()) return;
  const double t_end = rows.back().t_s;
  double sq = 0.0, last5 = 0.0, on_path5 = 0.0, on_path = 0.0;
  for (const LogRow& r : rows) {
    sq += r.error_m * r.error_m;
    if (r.t_s >= t_end - 5.0 - 1e-9) last5 = std::max(last5, r.error_m);
    if (r.t_s >= path_end_s - 5.0 && r.t_s < path_end_s) on_path5 = std::max(on_path5, r.error_m);
    if (r.t_s < path_end_s) on_path = std::max(on_path, r.error_m);
  }
  sum.final_error_m = rows.back().error_m;
  sum.max_error_last_5s_m = last5;
  sum.max_error_on_path_last_5s_m = on_path5;
  sum.max_error_on_path_m = on_path;
  sum.rms_error_m = std::sqrt(sq / static_cast<double>(rows.size()));
  // Settle time: after the last row at or above 1 cm.
  sum.settle_time_s.reset();
  std::size_t i = rows.size();
  while (i > 0 && rows[i - 1].error_m < 0.01) --i;
  if (i == 0) {
    sum.settle_time_s = rows.front().t_s;
  } else if (i < rows.size()) {
    sum.settle_time_s = rows[i].t_s;
  }
}

void summarise_stop(const std::vector<LogRow>& rows, const Pose2<double>& goal, Summary& sum) {
  if (rows.empty()) return;
  sum.max_error_m = 0.0;
  sum.max_error_moving_m = 0.0;
  sum.stopped_at_s.reset();
  for (const LogRow& r : rows) {
    sum.max_error_m = std::max(sum.max_error_m, r.error_m);
    if (r.t_s < sum.trajectory_duration_s) sum.max_error_moving_m = std::max(sum.max_error_moving_m, r.error_m);
    if (!sum.stopped_at_s && r.ref_at_goal && std::fabs(r.v_m_s) < app::kGoalStopSpeed_m_s) sum.stopped_at_s = r.t_s;
  }
  const LogRow& e = rows.back();
  const double c = std::cos(goal.psi_rad), sn = std::sin(goal.psi_rad);
  const double dx = e.x_m - goal.x_m, dy = e.y_m - goal.y_m;
  sum.stop_error_along_m = c * dx + sn * dy;
  sum.stop_error_lateral_m = -sn * dx + c * dy;
  sum.stop_error_heading_rad = std::remainder(e.psi_rad - goal.psi_rad, 2.0 * M_PI);
  // The application's own report (the product latches it; the baselines report none).
  sum.goal_reached = e.goal_reached;
}

void summarise_cusps(const std::vector<LogRow>& rows, const std::vector<double>& cusp_t_s, double dwell_s,
                     const std::vector<Pose2<double>>& cusp_poses, Summary& sum) {
  sum.cusps = static_cast<std::int64_t>(cusp_poses.size());
  sum.cusp_poses = cusp_poses;
  sum.cusp_stop_max_along_m = sum.cusp_stop_max_lateral_m = sum.cusp_stop_max_heading_rad = 0.0;
  for (std::size_t k = 0; k < cusp_poses.size() && k < cusp_t_s.size(); ++k) {
    // The last row at or before the restart (the end of the dwell; the cusp's instant without one).
    const LogRow* at = nullptr;
    for (const LogRow& r : rows) {
      if (r.t_s > cusp_t_s[k] + dwell_s + 1e-9) break;
      at = &r;
    }
    if (at == nullptr) continue;
    const Pose2<double>& g = cusp_poses[k];
    const double c = std::cos(g.psi_rad), sn = std::sin(g.psi_rad);
    const double dx = at->x_m - g.x_m, dy = at->y_m - g.y_m;
    sum.cusp_stop_max_along_m = std::max(sum.cusp_stop_max_along_m, std::fabs(c * dx + sn * dy));
    sum.cusp_stop_max_lateral_m = std::max(sum.cusp_stop_max_lateral_m, std::fabs(-sn * dx + c * dy));
    sum.cusp_stop_max_heading_rad =
        std::max(sum.cusp_stop_max_heading_rad, std::fabs(std::remainder(at->psi_rad - g.psi_rad, 2.0 * M_PI)));
  }
}

namespace {

/// The reference's extremes on a 1 ms grid over [0, t_end]: acceleration and jerk along the
/// path (zero at constant speed) and the lateral acceleration v^2 |kappa|.
void reference_extremes(const SimTrajectory& ref, double t_end_s, Summary& sum) {
  sum.ref_max_accel_m_s2 = sum.ref_min_accel_m_s2 = sum.ref_max_jerk_m_s3 = sum.ref_max_lat_accel_m_s2 = 0.0;
  const std::int64_t n = static_cast<std::int64_t>(std::ceil(t_end_s * 1000.0));
  for (std::int64_t k = 0; k <= n; ++k) {
    trajectory::TrajectorySample<double> smp;
    if (ref.sample(static_cast<double>(k) * 1e-3, smp) != Status::Ok) continue;
    const double v = smp.d.has_path ? smp.d.speed_m_s : smp.d.v_m_s.norm();
    const double a = smp.d.has_path ? smp.d.accel_m_s2 : 0.0;
    const double j = smp.d.has_path ? std::fabs(smp.d.jerk_m_s3) : 0.0;
    sum.ref_max_accel_m_s2 = std::max(sum.ref_max_accel_m_s2, a);
    sum.ref_min_accel_m_s2 = std::min(sum.ref_min_accel_m_s2, a);
    sum.ref_max_jerk_m_s3 = std::max(sum.ref_max_jerk_m_s3, j);
    sum.ref_max_lat_accel_m_s2 = std::max(sum.ref_max_lat_accel_m_s2, v * v * std::fabs(smp.kappa_per_m));
  }
}

static_assert(kPathCapacity == app::kHostPathCapacity, "the host controller instances cover the sim's trajectory");

/// The scenario's controller parameters in scalar type S.
template <class S>
app::ControllerParams<S> params_as(const app::ControllerParams<double>& d) {
  app::ControllerParams<S> p;
  p.controller = d.controller;
  p.discretisation = d.discretisation;
  p.period_us = d.period_us;
  p.eps.eps_m = static_cast<S>(d.eps.eps_m);
  p.eps.k_p = static_cast<S>(d.eps.k_p);
  p.eps.k_d = static_cast<S>(d.eps.k_d);
  p.eps.v_min_ref_m_s = static_cast<S>(d.eps.v_min_ref_m_s);
  p.vehicle.wheelbase_m = static_cast<S>(d.vehicle.wheelbase_m);
  p.vehicle.max_steer_rad = static_cast<S>(d.vehicle.max_steer_rad);
  p.vehicle.max_steer_rate_rad_s = static_cast<S>(d.vehicle.max_steer_rate_rad_s);
  p.vehicle.max_accel_m_s2 = static_cast<S>(d.vehicle.max_accel_m_s2);
  p.vehicle.brake_accel_m_s2 = static_cast<S>(d.vehicle.brake_accel_m_s2);
  p.vehicle.v_min_steer_m_s = static_cast<S>(d.vehicle.v_min_steer_m_s);
  p.compensate_actuators = d.compensate_actuators;
  p.actuator.delay_steer_s = static_cast<S>(d.actuator.delay_steer_s);
  p.actuator.tau_steer_s = static_cast<S>(d.actuator.tau_steer_s);
  p.actuator.delay_accel_s = static_cast<S>(d.actuator.delay_accel_s);
  p.actuator.tau_accel_s = static_cast<S>(d.actuator.tau_accel_s);
  return p;
}

/// The scenario's baseline gains in scalar type S.
template <class S>
eval::BaselineParams<S> baselines_as(const eval::BaselineParams<double>& d) {
  eval::BaselineParams<S> p;
  p.pure_pursuit.k_lookahead_s = static_cast<S>(d.pure_pursuit.k_lookahead_s);
  p.pure_pursuit.l_min_m = static_cast<S>(d.pure_pursuit.l_min_m);
  p.pure_pursuit.search_back_s = static_cast<S>(d.pure_pursuit.search_back_s);
  p.pure_pursuit.search_ahead_s = static_cast<S>(d.pure_pursuit.search_ahead_s);
  p.stanley.k_gain = static_cast<S>(d.stanley.k_gain);
  p.stanley.k_soft_m_s = static_cast<S>(d.stanley.k_soft_m_s);
  p.stanley.search_back_s = static_cast<S>(d.stanley.search_back_s);
  p.stanley.search_ahead_s = static_cast<S>(d.stanley.search_ahead_s);
  p.speed.k_v_per_s = static_cast<S>(d.speed.k_v_per_s);
  p.speed.k_s_per_s = static_cast<S>(d.speed.k_s_per_s);
  return p;
}

/// Wall clock around each controller step (loop::BracketedController's probe): the host's
/// step time and the overrun count of the summary.
struct WallClockProbe {
  std::chrono::steady_clock::time_point t0{};
  double total_us{0.0}, max_us{0.0};
  std::int64_t period_us{0}, overruns{0};
  void before_step() { t0 = std::chrono::steady_clock::now(); }
  void after_step() {
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    total_us += us;
    max_us = std::max(max_us, us);
    if (us > static_cast<double>(period_us)) ++overruns;
  }
};

/// The closed loop (loop::run_closed_loop) with the controller in scalar type S over
/// `ref_s`; the hook logs one row per step, the error always measured against the double
/// reference `refd`.
template <class S, class RefS>
bool closed_loop(const Scenario& s, const SimTrajectory& refd, const RefS& ref_s, Plant& plant, std::int64_t lead_us,
                 RunResult& out, std::string& error) {
  eval::AnyController<S, RefS> ctl;
  const Status st = ctl.configure(params_as<S>(s.app), baselines_as<S>(s.baselines));
  if (st != Status::Ok) {
    error = std::string("scenario: controller parameters rejected (") + to_string(st) + ")";
    return false;
  }
  const std::int64_t t0_us = 0;
  ctl.start(ref_s, t0_us, lead_us);
  GaussianNoise noise(s.noise.seed);

  const std::int64_t T_us = ctl.period_us();
  const std::int64_t duration_us = static_cast<std::int64_t>(std::llround(s.duration_s * 1e6));
  const std::int64_t n = duration_us / T_us + 1;

  out.rows.clear();
  out.rows.reserve(static_cast<std::size_t>(n));
  Summary& sum = out.summary;
  sum = Summary{};
  sum.scenario = s.name;
  sum.controller = app::to_string(s.app.controller);
  sum.discretisation = app::to_string(s.app.discretisation);
  sum.scalar = to_string(s.scalar);
  sum.rate_hz = s.rate_hz;
  sum.period_us = T_us;
  sum.duration_s = s.duration_s;
  sum.path_end_s = refd.duration_s();
  sum.path_length_m = refd.length_m();
  sum.noise = s.noise.enabled();
  sum.seed = s.noise.seed;

  WallClockProbe wall;
  wall.period_us = T_us;
  loop::BracketedController<eval::AnyController<S, RefS>, WallClockProbe> timed(ctl, wall);
  const auto sensor = [&](const PlantState& ps) {
    return loop::exact_measurement<S>(measure(ps, s.noise, noise));
  };
  const auto log_row = [&](std::int64_t, std::int64_t t_us, const PlantState& ps, const app::ControllerOutput<S>& o) {
    if (t_us < t0_us) return;  // the lead-in of a compensating controller (lead_in_us) is not logged
    const app::ActuatorCommand<double> cmd = loop::command_as<double>(o.cmd);
    LogRow r;
    r.t_s = static_cast<double>(t_us - t0_us) * 1e-6;
    r.x_m = ps.x_m;
    r.y_m = ps.y_m;
    r.psi_rad = ps.psi_rad;
    r.v_m_s = ps.v_m_s;
    r.steer_rad = ps.steer_rad;
    r.steer_rate_rad_s = cmd.steer_rate_rad_s;
    r.accel_m_s2 = cmd.accel_m_s2;
    // Reference at t_k (also when the step refused to compute, from the trajectory itself).
    trajectory::TrajectorySample<double> smp;
    refd.sample(r.t_s, smp);
    const ReferenceDerivatives<double>& d = smp.d;
    r.v_ref_m_s = d.has_path ? d.speed_m_s : d.v_m_s.norm();
    r.a_ref_m_s2 = d.has_path ? d.accel_m_s2 : 0.0;
    r.kappa_ref_per_m = smp.kappa_per_m;
    r.ref_at_goal = d.at_goal;
    r.goal_reached = o.diag.goal_reached;
    r.x_ref_m = d.p_m.x();
    r.y_ref_m = d.p_m.y();
    r.q_eps_x_m = m::convert<double>(o.diag.q_eps_m.x());
    r.q_eps_y_m = m::convert<double>(o.diag.q_eps_m.y());
    r.q_epsr_x_m = m::convert<double>(o.diag.q_eps_r_m.x());
    r.q_epsr_y_m = m::convert<double>(o.diag.q_eps_r_m.y());
    r.error_m = std::hypot(ps.x_m - d.p_m.x(), ps.y_m - d.p_m.y());
    r.status = o.status;
    r.in_proven_region = o.diag.in_proven_region;
    out.rows.push_back(r);

    if (o.status != Status::Ok) ++sum.steps_not_ok;
    if (!o.diag.in_proven_region) ++sum.steps_outside_proven_region;
    if (o.diag.steer_saturated) ++sum.steps_steer_saturated;
    if (o.diag.accel_saturated) ++sum.steps_accel_saturated;
    sum.max_abs_steer_rate_rad_s = std::max(sum.max_abs_steer_rate_rad_s, std::fabs(cmd.steer_rate_rad_s));
    sum.max_abs_accel_m_s2 = std::max(sum.max_abs_accel_m_s2, std::fabs(cmd.accel_m_s2));
  };
  const std::int64_t lead_steps = lead_us / T_us;
  const Status ls = loop::run_closed_loop(loop::LoopTiming{t0_us - lead_steps * T_us, T_us, n + lead_steps}, timed,
                                          plant, sensor, log_row);
  if (ls != Status::Ok) {
    error = std::string("plant state not finite after t = ") + std::to_string(out.rows.back().t_s) + " s (" +
            to_string(ls) + ")";
    return false;
  }
  sum.steps = n;
  sum.max_step_us = wall.max_us;
  sum.overruns = wall.overruns;
  sum.mean_step_us = wall.total_us / static_cast<double>(n);
  summarise(out.rows, sum.path_end_s, sum);
  sum.profiled = refd.profiled();
  sum.trajectory_duration_s = refd.duration_s();
  summarise_stop(out.rows, s.waypoints.back(), sum);
  reference_extremes(refd, s.duration_s, sum);
  sum.planner = config::to_string(s.planner);
  if (!s.leg_planners.empty()) sum.planner = "per_leg";
  std::vector<double> cusp_t;
  std::vector<Pose2<double>> cusp_p;
  for (std::size_t k = 1; k <= refd.cusps(); ++k) {
    cusp_t.push_back(refd.cusp_time_s(k));
    cusp_p.push_back(refd.cusp_pose(k));
  }
  summarise_cusps(out.rows, cusp_t, refd.profiled() ? refd.profile().limits().cusp_dwell_s : 0.0, cusp_p, sum);
  return true;
}

/// The application in scalar S over the double path converted segment by segment (as an ECU
/// with a single-precision FPU, or without FPU for Fixed, would receive it: each field rounded
/// once); the error is still measured against the double reference.
template <class S>
bool closed_loop_in(const Scenario& s, const SimTrajectory& refd, Plant& plant, std::int64_t lead_us, RunResult& out,
                    std::string& error) {
  using RefS = trajectory::CcTrajectory<S, kPathCapacity, trajectory::profile_capacity(kPathCapacity)>;
  auto path_s = std::make_unique<planner::CcPath<S, kPathCapacity>>();
  for (const planner::Segment<double>& g : refd.path()) {
    planner::Segment<S> f;
    f.type = g.type;
    f.direction = g.direction;
    f.start = Pose2<S>{m::convert<S>(g.start.x_m), m::convert<S>(g.start.y_m), m::convert<S>(g.start.psi_rad)};
    f.length_m = m::convert<S>(g.length_m);
    f.kappa_start_per_m = m::convert<S>(g.kappa_start_per_m);
    f.sigma_per_m2 = m::convert<S>(g.sigma_per_m2);
    path_s->push(f);
  }
  auto ref_s = std::make_unique<RefS>();
  Status st = Status::Ok;
  if (s.has_profile) {
    // The speed profile built in S from the scenario's limits (each rounded once), as the
    // ECU would build it from its configuration.
    trajectory::ProfileLimits<S> ls;
    ls.speed_m_s = m::convert<S>(s.speed_m_s);
    ls.v_start_m_s = m::convert<S>(s.profile.v_start_m_s);
    ls.accel_max_m_s2 = m::convert<S>(s.profile.accel_max_m_s2);
    ls.decel_max_m_s2 = m::convert<S>(s.profile.decel_max_m_s2);
    ls.jerk_max_m_s3 = m::convert<S>(s.profile.jerk_max_m_s3);
    ls.lat_accel_max_m_s2 = m::convert<S>(s.profile.lat_accel_max_m_s2);
    ls.stop_at_end = s.profile.stop_at_end;
    ls.cusp_dwell_s = m::convert<S>(s.profile.cusp_dwell_s);
    st = ref_s->build(*path_s, ls);
  } else {
    st = ref_s->build(*path_s, m::convert<S>(s.speed_m_s));
  }
  if (st != Status::Ok) {
    error = std::string("scenario: ") + to_string(s.scalar) + " trajectory could not be built (" + to_string(st) + ")";
    return false;
  }
  return closed_loop<S>(s, refd, *ref_s, plant, lead_us, out, error);
}

}  // namespace

std::int64_t lead_in_us(const Scenario& s) {
  const bool product = s.app.controller == app::ControllerType::ZeroErrorEps ||
                       s.app.controller == app::ControllerType::PlainEps;
  if (!s.start_on_reference || !s.app.compensate_actuators || !product) return 0;
  const double d = std::max(s.app.actuator.delay_steer_s, s.app.actuator.delay_accel_s);
  // Whole periods covering the longest dead time, plus two (the lag inversion's previous input).
  const std::int64_t T_us = s.app.period_us;
  return (static_cast<std::int64_t>(std::ceil(d * 1e6 / static_cast<double>(T_us))) + 2) * T_us;
}

bool run_scenario(const Scenario& s, RunResult& out, std::string& error) {
  auto ref = std::make_unique<SimTrajectory>();
  if (!build_reference(s, *ref, error)) return false;
  Plant plant;
  if (!plant.configure(s.plant)) {
    error = "scenario: plant parameters out of range";
    return false;
  }
  const std::int64_t lead_us = lead_in_us(s);
  if (s.start_on_reference) {
    // On x_r at the start of the run: t = 0, or the lead-in's start (t = -lead) for a
    // controller that compensates dead times (lead_in_us).
    trajectory::TrajectorySample<double> smp;
    ref->sample(-static_cast<double>(lead_us) * 1e-6, smp);
    PlantState init;
    init.x_m = smp.d.p_m.x();
    init.y_m = smp.d.p_m.y();
    init.psi_rad = smp.psi_rad;
    init.v_m_s = ref->profiled() ? smp.d.speed_m_s : ref->speed_m_s();
    if (smp.d.direction < 0) {  // starting on a reverse run: reversing, in reverse gear
      init.v_m_s = -init.v_m_s;
      init.gear = -1;
    }
    init.steer_rad = std::atan(s.plant.wheelbase_m * smp.kappa_per_m);
    plant.reset(init);
  } else {
    plant.reset(s.initial);
  }
  if (s.scalar == ControllerScalar::Float) return closed_loop_in<float>(s, *ref, plant, lead_us, out, error);
  if (s.scalar == ControllerScalar::Fixed) return closed_loop_in<Fixed>(s, *ref, plant, lead_us, out, error);
  return closed_loop<double>(s, *ref, *ref, plant, lead_us, out, error);
}

}  // namespace sim
}  // namespace ztrack
