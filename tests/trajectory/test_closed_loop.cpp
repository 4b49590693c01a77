// Closed loop (sec:Simulation-Results): the zero-error eps-tracker (thm:eps-path-tracking)
// drives a unicycle (eq:unicycle_dynamics, core RK4 model, inputs held for each 10 ms
// control period) along the CC trajectory through the paper's waypoints
// [0,0,0], [30,5,5pi/4], [50,0,pi/4] with kappa_max = 0.2 1/m, sigma_max = 0.05 1/m^2
// (NOTES erratum 5), v = 5 m/s, eps = 5 m, at 100 Hz, starting off the trajectory.
// Two hold schemes for the 10 ms control period:
//   Zoh:      the law at (t_k, x_k), held; the discretisation leaves an O(T) error floor
//             (measured 6.7 mm at T = 10 ms, 0.9 mm at 1 ms);
//   Midpoint: the law at (t_k, x_k) predicts the state at t_k + T/2 (RK4 on the unicycle),
//             the law is evaluated again there, and its feed-forward qdd_eps_r(t_k + T/2) is
//             replaced by the exact mean over the hold interval, (qd_eps_r(t_k + T) -
//             qd_eps_r(t_k)) / T, which stays exact across the jumps of the CC trajectory's
//             jerk at clothoid ends (the scheme of core/app's Discretisation::Midpoint).
#include <cmath>
#include <cstdio>
#include <type_traits>

#include "scalar_testing.hpp"
#include "ztrack/control/eps_tracker.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/model/unicycle.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

// CppUTest last: its leak detector redefines operator new for what follows.
#include "CppUTest/TestHarness.h"

using ztrack::Pose2;
using ztrack::Status;

namespace {

struct Unicycle {
  double x, y, psi, v, omega;
};

/// One RK4 step of the core unicycle model (eq:unicycle_dynamics) with the inputs held.
Unicycle rk4(const Unicycle& q, double a, double alpha, double h) {
  ztrack::model::UnicycleStateVec<double> x;
  x << q.x, q.y, q.psi, q.v, q.omega;
  x = ztrack::model::rk4_step(ztrack::model::UnicycleModel<double>{a, alpha}, x, h);
  return {x(0), x(1), x(2), x(3), x(4)};
}

struct LoopResult {
  double duration_s = 0;
  double initial_error_m = 0;
  double max_error_late_m = 0;   // max |x - x_r| over the last part of the CC trajectory
  double final_error_m = 0;      // |x - x_r| at the end of the run-out
  int bad_steps = 0;             // tracker steps with status != Ok
};

enum class Hold { Zoh, Midpoint };

/// q_eps_r's velocity and acceleration at t (eq:eps-trajectory, eq:reference_trajectory).
template <class S, class Trj>
bool eps_rates(const Trj& trj, S t, S eps_m, ztrack::Vec2<S>& qd, ztrack::Vec2<S>& qdd) {
  ztrack::ReferenceDerivatives<S> d;
  if (trj.evaluate(t, d) != Status::Ok) return false;
  ztrack::control::FlatStates<S> f;
  ztrack::control::EpsTrajectoryPoint<S> e;
  if (ztrack::control::eps_trajectory<S>(d, eps_m, S(0.1), f, e) != Status::Ok) return false;
  qd = e.qd_m_s;
  qdd = e.qdd_m_s2;
  return true;
}

template <class S>
ztrack::control::VehicleState<S> vehicle_state(const Unicycle& q) {
  return ztrack::control::VehicleState<S>{S(q.x), S(q.y), S(q.psi), S(q.v), S(q.omega), S(0)};
}

template <class S>
LoopResult run_closed_loop(const Unicycle& x0, double late_from_s, double runout_s, Hold hold) {
  constexpr std::size_t kCap = 32;
  // Planned in S (float, double), or for Fixed in double with each segment's fields rounded
  // once (planning stays in double, docs/fixed-point.md).
  using PS = std::conditional_t<ztrack_test::is_fixed<S>(), double, S>;
  ztrack::planner::CcPlanner<PS> planner;
  CHECK_EQUAL(int(Status::Ok), int(planner.configure({PS(0.2), PS(0.05)})));
  const Pose2<PS> wp[3] = {{PS(0), PS(0), PS(0)}, {PS(30), PS(5), PS(5.0 * M_PI / 4.0)}, {PS(50), PS(0), PS(M_PI / 4.0)}};
  ztrack::planner::CcPath<PS, kCap> planned;
  CHECK_EQUAL(int(Status::Ok), int(planner.plan_waypoints(wp, 3, planned)));
  ztrack::planner::CcPath<S, kCap> path;
  for (const ztrack::planner::Segment<PS>& g : planned) {
    ztrack::planner::Segment<S> f;
    f.type = g.type;
    f.direction = g.direction;
    f.start = Pose2<S>{ztrack::m::convert<S>(g.start.x_m), ztrack::m::convert<S>(g.start.y_m),
                       ztrack::m::convert<S>(g.start.psi_rad)};
    f.length_m = ztrack::m::convert<S>(g.length_m);
    f.kappa_start_per_m = ztrack::m::convert<S>(g.kappa_start_per_m);
    f.sigma_per_m2 = ztrack::m::convert<S>(g.sigma_per_m2);
    CHECK_EQUAL(int(Status::Ok), int(path.push(f)));
  }
  ztrack::trajectory::CcTrajectory<S, kCap> trj;
  CHECK_EQUAL(int(Status::Ok), int(trj.build(path, S(5))));
  ztrack::control::ZeroErrorTracker<S> tracker;
  // poles of each point-control axis at -2, -2 (k_p = 4, k_d = 4)
  CHECK_EQUAL(int(Status::Ok), int(tracker.configure({S(5), S(4), S(4), S(0.1)})));

  LoopResult r;
  r.duration_s = ztrack_test::to_double(trj.duration_s());
  const double dt = 0.01;
  const int steps = int(std::ceil((r.duration_s + runout_s) / dt));
  Unicycle q = x0;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    ztrack::ReferenceDerivatives<S> d;
    CHECK_EQUAL(int(Status::Ok), int(trj.evaluate(S(t), d)));
    const double err = std::hypot(q.x - ztrack_test::to_double(d.p_m.x()), q.y - ztrack_test::to_double(d.p_m.y()));
    if (k == 0) r.initial_error_m = err;
    if (t >= late_from_s && t <= r.duration_s) r.max_error_late_m = std::fmax(r.max_error_late_m, err);
    r.final_error_m = err;
    ztrack::control::TrackerOutput<S> u = tracker.step(trj, S(t), vehicle_state<S>(q));
    if (u.status != Status::Ok) ++r.bad_steps;
    if (hold == Hold::Midpoint) {
      const Unicycle qm = rk4(q, ztrack_test::to_double(u.a_m_s2), ztrack_test::to_double(u.alpha_rad_s2), dt / 2);
      u = tracker.step(trj, S(t + dt / 2), vehicle_state<S>(qm));
      if (u.status != Status::Ok) ++r.bad_steps;
      ztrack::Vec2<S> qd0, qd1, qdm, qdd_unused, qddm;
      const S eps_m = tracker.params().eps_m;
      if (!eps_rates<S>(trj, S(t), eps_m, qd0, qdd_unused) || !eps_rates<S>(trj, S(t + dt), eps_m, qd1, qdd_unused) ||
          !eps_rates<S>(trj, S(t + dt / 2), eps_m, qdm, qddm)) {
        ++r.bad_steps;
      }
      const ztrack::Vec2<S> du = (qd1 - qd0) / S(dt) - qddm;
      const ztrack::Vec2<S> da = ztrack::control::r_eps_inv<S>(S(qm.psi), eps_m) * du;
      u.a_m_s2 += da(0);
      u.alpha_rad_s2 += da(1);
    }
    q = rk4(q, ztrack_test::to_double(u.a_m_s2), ztrack_test::to_double(u.alpha_rad_s2), dt);
  }
  return r;
}

}  // namespace

TEST_GROUP(CcTrajectoryClosedLoop){};

// Starting 1 m beside the start with a 0.2 rad heading error and 4 m/s instead of 5 m/s,
// the vehicle converges onto x_r itself (not onto a point eps away): from t = 12 s to the
// end of the trajectory (T = 15.7 s) the error stays below 1e-3 m with the midpoint hold.
TEST(CcTrajectoryClosedLoop, ZeroErrorOnPaperWaypointsDouble) {
  const LoopResult r = run_closed_loop<double>({0.0, 1.0, 0.2, 4.0, 0.0}, 12.0, 5.0, Hold::Midpoint);
  std::printf("\n[closed loop, double, midpoint] T = %.3f s, initial error %.3f m, max error t in [12 s, T] %.3g m, "
              "after 5 s run-out %.3g m\n",
              r.duration_s, r.initial_error_m, r.max_error_late_m, r.final_error_m);
  CHECK_EQUAL(0, r.bad_steps);
  CHECK(r.duration_s > 14.0);
  CHECK(r.initial_error_m > 0.9);
  DOUBLES_EQUAL(0.0, r.max_error_late_m, 1e-3);
  DOUBLES_EQUAL(0.0, r.final_error_m, 1e-4);
}

// Starting exactly on the reference (x_r(0), psi_r(0), v = 5, omega = 0), the error stays
// below 1e-3 m over the whole trajectory, through every clothoid/arc/line joint.
TEST(CcTrajectoryClosedLoop, StaysOnTrajectoryFromExactStartDouble) {
  const LoopResult r = run_closed_loop<double>({0.0, 0.0, 0.0, 5.0, 0.0}, 0.0, 2.0, Hold::Midpoint);
  std::printf("\n[closed loop, double, midpoint, exact start] max error t in [0, T] %.3g m\n", r.max_error_late_m);
  CHECK_EQUAL(0, r.bad_steps);
  DOUBLES_EQUAL(0.0, r.initial_error_m, 0.0);
  DOUBLES_EQUAL(0.0, r.max_error_late_m, 1e-3);
}

// The same loop with the whole controller side (planner, trajectory, tracker) in float.
TEST(CcTrajectoryClosedLoop, ZeroErrorOnPaperWaypointsFloat) {
  const LoopResult r = run_closed_loop<float>({0.0, 1.0, 0.2, 4.0, 0.0}, 12.0, 5.0, Hold::Midpoint);
  std::printf("\n[closed loop, float, midpoint] T = %.3f s, max error t in [12 s, T] %.3g m, after run-out %.3g m\n",
              r.duration_s, r.max_error_late_m, r.final_error_m);
  CHECK_EQUAL(0, r.bad_steps);
  DOUBLES_EQUAL(0.0, r.max_error_late_m, 1e-3);
  DOUBLES_EQUAL(0.0, r.final_error_m, 1e-3);
}

// The same loop with the controller side (trajectory, tracker, midpoint correction) in Fixed
// (Q31.32) over the path planned in double. The bounds are the discretisation's, as for double
// (1e-3 m late, 1e-4 m after the run-out): Fixed's absolute resolution 2.3e-10 m and the
// path's rounding (each segment field within 0.5 ulp, its end pose within ~14 ulp, the
// clothoid bound of docs/fixed-point.md) sit 5 orders below them; its figures are double's to 1e-6.
TEST(CcTrajectoryClosedLoop, ZeroErrorOnPaperWaypointsFixed) {
  const LoopResult r = run_closed_loop<ztrack::Fixed>({0.0, 1.0, 0.2, 4.0, 0.0}, 12.0, 5.0, Hold::Midpoint);
  const LoopResult rd = run_closed_loop<double>({0.0, 1.0, 0.2, 4.0, 0.0}, 12.0, 5.0, Hold::Midpoint);
  std::printf("\n[closed loop, fixed, midpoint] T = %.3f s, max error t in [12 s, T] %.3g m, after run-out %.3g m\n",
              r.duration_s, r.max_error_late_m, r.final_error_m);
  CHECK_EQUAL(0, r.bad_steps);
  DOUBLES_EQUAL(0.0, r.max_error_late_m, 1e-3);
  DOUBLES_EQUAL(0.0, r.final_error_m, 1e-4);
  DOUBLES_EQUAL(rd.duration_s, r.duration_s, 1e-6);
  DOUBLES_EQUAL(rd.max_error_late_m, r.max_error_late_m, 1e-6);
  CHECK(ztrack::m::arith_status<ztrack::Fixed>() == Status::Ok);
}

// With a plain zero-order hold the error floor is O(T): a few millimetres at 100 Hz, still
// far below the eps = 5 m of plain eps-tracking (lem:converge_unicycle).
TEST(CcTrajectoryClosedLoop, ZeroOrderHoldFloorDouble) {
  const LoopResult r = run_closed_loop<double>({0.0, 1.0, 0.2, 4.0, 0.0}, 12.0, 5.0, Hold::Zoh);
  std::printf("\n[closed loop, double, zoh] max error t in [12 s, T] %.3g m, after 5 s run-out %.3g m\n",
              r.max_error_late_m, r.final_error_m);
  CHECK_EQUAL(0, r.bad_steps);
  DOUBLES_EQUAL(0.0, r.max_error_late_m, 1e-2);
  DOUBLES_EQUAL(0.0, r.final_error_m, 1e-3);
}
