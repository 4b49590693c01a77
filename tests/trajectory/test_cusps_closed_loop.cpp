// The product controller (app::TrackingController, midpoint, 100 Hz) on the bicycle plant with
// its gear (loop::BicyclePlant) through CC-Reeds-Shepp paths with cusps
// (docs/reverse-and-cusps.md): starting on the path at rest, the largest position error while
// moving stays below 1 cm; at every cusp the vehicle stops within the stop tolerance of the
// speed profile (1 cm along and across, 0.5 deg), holds its steering while it stands (steering
// rate 0), engages the other gear at rest and goes on; the command never asks a gear against
// the motion, never holds a NaN, its steering angle never jumps (|d phi_cmd| <= max rate x T);
// the final pose is within 2 cm and 1 deg of the goal.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pose_helpers.hpp"
#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/loop/bicycle_plant.hpp"
#include "ztrack/planner/cc_reeds_shepp.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using ztrack::Pose2;
using ztrack::Status;

namespace {

constexpr std::size_t kCap = 64;
using Trj = ztrack::trajectory::CcTrajectory<double, kCap, ztrack::trajectory::profile_capacity(kCap)>;
constexpr double kDeg = M_PI / 180.0;

struct CuspRun {
  double max_err_moving_m{0};
  double max_cusp_along_m{0}, max_cusp_lat_m{0}, max_cusp_heading_rad{0};
  double final_along_m{0}, final_lat_m{0}, final_heading_rad{0};
  double max_rate_at_rest{0};
  double max_dphi_cmd{0};
  long gear_against_motion{0};
  long gear_changes{0};
  long not_finite{0};
  std::size_t cusps{0};
  bool goal_reached{false};
};

/// Pose error (along, lateral, heading) of (x, y, psi) in the frame of pose g.
void frame_error(double x, double y, double psi, const Pose2<double>& g, double& along, double& lat, double& head) {
  const double c = std::cos(g.psi_rad), s = std::sin(g.psi_rad);
  along = c * (x - g.x_m) + s * (y - g.y_m);
  lat = -s * (x - g.x_m) + c * (y - g.y_m);
  head = std::remainder(psi - g.psi_rad, 2 * M_PI);
}

CuspRun run_route(const Pose2<double>* wp, std::size_t n, double eps_m) {
  ztrack::planner::CcRsPlanner<double> pl;
  CHECK(pl.configure({0.2, 0.1}) == Status::Ok);
  ztrack::planner::CcPath<double, kCap> path;
  CHECK(pl.plan_waypoints(wp, n, path) == Status::Ok);
  ztrack::trajectory::ProfileLimits<double> lim;
  lim.speed_m_s = 2.0;
  lim.accel_max_m_s2 = 1.0;
  lim.decel_max_m_s2 = 1.0;
  lim.jerk_max_m_s3 = 1.0;
  lim.lat_accel_max_m_s2 = 1.0;
  lim.cusp_dwell_s = 0.5;
  Trj trj;
  CHECK(trj.build(path, lim) == Status::Ok);
  ztrack::app::ControllerParams<double> p;
  p.eps.eps_m = eps_m;
  p.eps.k_p = 1.0;
  p.eps.k_d = 2.0;
  ztrack::app::TrackingController<double, Trj> ctl;
  CHECK(ctl.configure(p) == Status::Ok);
  CHECK(ctl.start(trj, 0) == Status::Ok);
  ztrack::loop::BicyclePlant<double> plant;
  ztrack::loop::BicyclePlantParams<double> pp;
  pp.wheelbase_m = p.vehicle.wheelbase_m;
  pp.max_steer_rad = p.vehicle.max_steer_rad;
  pp.max_steer_rate_rad_s = p.vehicle.max_steer_rate_rad_s;
  pp.max_accel_m_s2 = p.vehicle.max_accel_m_s2;
  CHECK(plant.configure(pp) == Status::Ok);
  ztrack::loop::BicyclePlantState<double> s0;
  s0.x_m = wp[0].x_m;
  s0.y_m = wp[0].y_m;
  s0.psi_rad = wp[0].psi_rad;
  s0.gear = path[0].direction;  // the first run's gear engaged (the plant would engage it at rest)
  plant.reset(s0);
  CuspRun r;
  r.cusps = trj.cusps();
  std::vector<bool> cusp_checked(trj.cusps() + 1, false);
  const double T = 0.01;
  const long steps = long((trj.duration_s() + 3.0) / T);
  double last_cmd_phi = 0.0;
  int last_gear = path[0].direction;
  for (long k = 0; k <= steps; ++k) {
    const double t = double(k) * T;
    const auto& s = plant.state();
    ztrack::trajectory::TrajectorySample<double> smp;
    trj.sample(t, smp);
    const double err = std::hypot(s.x_m - smp.d.p_m.x(), s.y_m - smp.d.p_m.y());
    if (t < trj.duration_s() && smp.d.speed_m_s > 0.0) r.max_err_moving_m = std::max(r.max_err_moving_m, err);
    // The stop on cusp k: the pose when the dwell is half over.
    for (std::size_t c = 1; c <= trj.cusps(); ++c) {
      if (cusp_checked[c] || t < trj.cusp_time_s(c) + 0.5 * lim.cusp_dwell_s) continue;
      cusp_checked[c] = true;
      double a, l, h;
      frame_error(s.x_m, s.y_m, s.psi_rad, trj.cusp_pose(c), a, l, h);
      r.max_cusp_along_m = std::max(r.max_cusp_along_m, std::fabs(a));
      r.max_cusp_lat_m = std::max(r.max_cusp_lat_m, std::fabs(l));
      r.max_cusp_heading_rad = std::max(r.max_cusp_heading_rad, std::fabs(h));
    }
    if (s.gear != last_gear) {
      ++r.gear_changes;
      last_gear = s.gear;
    }
    const ztrack::app::Measurement<double> meas{s.x_m, s.y_m, s.psi_rad, s.v_m_s, s.steer_rad};
    const ztrack::app::ControllerOutput<double> o = ctl.step(k * 10000, meas);
    if (!(std::isfinite(o.cmd.steer_rad) && std::isfinite(o.cmd.steer_rate_rad_s) && std::isfinite(o.cmd.accel_m_s2))) {
      ++r.not_finite;
    }
    if ((o.cmd.gear < 0 && s.v_m_s > 1e-3) || (o.cmd.gear > 0 && s.v_m_s < -1e-3)) ++r.gear_against_motion;
    if (s.v_m_s == 0.0 && smp.d.at_cusp) r.max_rate_at_rest = std::max(r.max_rate_at_rest, std::fabs(o.cmd.steer_rate_rad_s));
    if (k > 0) r.max_dphi_cmd = std::max(r.max_dphi_cmd, std::fabs(o.cmd.steer_rad - last_cmd_phi));
    last_cmd_phi = o.cmd.steer_rad;
    r.goal_reached = o.diag.goal_reached;
    CHECK(plant.advance(o.cmd, T) == Status::Ok);
  }
  const auto& e = plant.state();
  frame_error(e.x_m, e.y_m, e.psi_rad, wp[n - 1], r.final_along_m, r.final_lat_m, r.final_heading_rad);
  return r;
}

void check(const char* name, const CuspRun& r, std::size_t min_cusps) {
  std::printf("\n[cusps closed loop] %s: %zu cusps, %ld gear changes; max error moving %.2e m; cusp stops "
              "along %.2e lateral %.2e m heading %.2e deg; final along %.2e lateral %.2e m heading %.2e deg; "
              "steering rate at rest %.1e; max |dphi_cmd| %.4f rad\n",
              name, r.cusps, r.gear_changes, r.max_err_moving_m, r.max_cusp_along_m, r.max_cusp_lat_m,
              r.max_cusp_heading_rad / kDeg, r.final_along_m, r.final_lat_m, r.final_heading_rad / kDeg,
              r.max_rate_at_rest, r.max_dphi_cmd);
  CHECK(r.cusps >= min_cusps);
  CHECK_EQUAL(long(r.cusps), r.gear_changes);
  CHECK_EQUAL(0L, r.not_finite);
  CHECK_EQUAL(0L, r.gear_against_motion);
  CHECK(r.max_err_moving_m <= 0.01);
  CHECK(r.max_cusp_along_m <= 0.01);
  CHECK(r.max_cusp_lat_m <= 0.01);
  CHECK(r.max_cusp_heading_rad <= 0.5 * kDeg);
  CHECK(std::fabs(r.final_along_m) <= 0.02);
  CHECK(std::fabs(r.final_lat_m) <= 0.02);
  CHECK(std::fabs(r.final_heading_rad) <= 1.0 * kDeg);
  DOUBLES_EQUAL(0.0, r.max_rate_at_rest, 0.0);
  CHECK(r.max_dphi_cmd <= 2.0 * 0.01 * (1 + 1e-12));
  CHECK(r.goal_reached);
}

}  // namespace

TEST_GROUP(CuspsClosedLoop){};

TEST(CuspsClosedLoop, SidewaysShiftTwoCusps) {
  const Pose2<double> wp[2] = {{0, 0, 0}, {0, 2, 0}};
  check("shift 2 m, eps 1 m", run_route(wp, 2, 1.0), 2);
}

TEST(CuspsClosedLoop, TurnAroundRoute) {
  const Pose2<double> wp[3] = {{0, 0, 0}, {-2, 1, M_PI}, {6, 8, 0.5 * M_PI}};
  check("three waypoints, eps 1 m", run_route(wp, 3, 1.0), 1);
}
