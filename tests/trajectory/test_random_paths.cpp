// CcTrajectory on 500 planned CC-Dubins paths (seeded random queries, kappa_max 0.2 1/m,
// sigma_max 0.05 1/m^2, v = 5 m/s): the trajectory is C^2 at every joint (p, dp, ddp
// continuous to within what one step h of the jerk explains), |ddp| <= v^2 kappa_max,
// |dddp| <= v^3 (sigma_max + kappa_max^2), and it starts at the start pose and ends at the goal.
#include <cmath>
#include <cstdio>

#include "pose_helpers.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

// CppUTest last: its leak detector redefines operator new for what follows.
#include "CppUTest/TestHarness.h"

using ztrack::Pose2;
using ztrack::Status;
using ztrack::trajectory::TrajectorySample;

TEST_GROUP(CcTrajectoryRandomPaths){};

TEST(CcTrajectoryRandomPaths, C2AtJointsAndBoundedDerivatives) {
  constexpr std::size_t kCap = 16;
  const double kappa_max = 0.2, sigma_max = 0.05, v = 5.0;
  ztrack::planner::CcPlanner<double> planner;
  CHECK_EQUAL(int(Status::Ok), int(planner.configure({kappa_max, sigma_max})));
  ztrack_test::RandomPoses poses(0x7a3c0001u, 20.0);
  const double a_bound = v * v * kappa_max;
  const double j_bound = v * v * v * (sigma_max + kappa_max * kappa_max);
  const double h = 1e-6;
  double worst_dp = 0, worst_dv = 0, worst_da = 0, worst_a = 0, worst_j = 0, worst_end = 0;
  int joints = 0;
  for (int k = 0; k < 500; ++k) {
    const Pose2<double> a = poses.next();
    const Pose2<double> b = poses.next();
    ztrack::planner::CcPath<double, kCap> path;
    CHECK_EQUAL(int(Status::Ok), int(planner.plan(a, b, path)));
    ztrack::trajectory::CcTrajectory<double, kCap> trj;
    CHECK_EQUAL(int(Status::Ok), int(trj.build(path, v)));
    TrajectorySample<double> s0, s1;
    CHECK_EQUAL(int(Status::Ok), int(trj.sample(0.0, s0)));
    CHECK_EQUAL(int(Status::Ok), int(trj.sample(trj.duration_s(), s1)));
    worst_end = std::fmax(worst_end, std::hypot(s0.d.p_m.x() - a.x_m, s0.d.p_m.y() - a.y_m));
    worst_end = std::fmax(worst_end, std::hypot(s1.d.p_m.x() - b.x_m, s1.d.p_m.y() - b.y_m));
    worst_end = std::fmax(worst_end, ztrack_test::heading_diff_rad(s1.psi_rad, b.psi_rad));
    // joints, including the end of the path into the run-out
    for (std::size_t i = 1; i <= trj.size(); ++i) {
      const double ti = i < trj.size() ? trj.segment_start_s(i) : trj.duration_s();
      if (ti - h <= 0.0) continue;
      TrajectorySample<double> l, r;
      CHECK_EQUAL(int(Status::Ok), int(trj.sample(ti - h, l)));
      CHECK_EQUAL(int(Status::Ok), int(trj.sample(ti, r)));
      worst_dp = std::fmax(worst_dp, ((r.d.p_m - l.d.p_m).norm() - v * h));
      worst_dv = std::fmax(worst_dv, (r.d.v_m_s - l.d.v_m_s).norm());
      worst_da = std::fmax(worst_da, (r.d.a_m_s2 - l.d.a_m_s2).norm());
      ++joints;
    }
    for (int q = 0; q <= 200; ++q) {
      TrajectorySample<double> s;
      CHECK_EQUAL(int(Status::Ok), int(trj.sample(trj.duration_s() * q / 200.0, s)));
      worst_a = std::fmax(worst_a, s.d.a_m_s2.norm());
      worst_j = std::fmax(worst_j, s.d.j_m_s3.norm());
    }
  }
  std::printf("\n[trajectory random paths] %d joints, over [t_i - h, t_i], h = 1e-6 s: |p| change - v h %.3g m, "
              "dp change %.3g m/s, ddp change %.3g m/s^2; max |ddp| %.6g (bound %.6g), max |dddp| %.6g "
              "(bound %.6g); start/goal error %.3g\n",
              joints, worst_dp, worst_dv, worst_da, worst_a, a_bound, worst_j, j_bound, worst_end);
  CHECK(joints > 2000);
  DOUBLES_EQUAL(0.0, worst_dp, 1e-9);
  DOUBLES_EQUAL(0.0, worst_dv, 1.01 * a_bound * h + 1e-9);  // dp continuous
  DOUBLES_EQUAL(0.0, worst_da, 1.01 * j_bound * h + 1e-9);  // ddp continuous (no curvature jump)
  CHECK(worst_a <= a_bound * (1.0 + 1e-12));
  CHECK(worst_j <= j_bound * (1.0 + 1e-12));
  DOUBLES_EQUAL(0.0, worst_end, 1e-9);
}
