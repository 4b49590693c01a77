// The paper's closed loop with the Q31.32 controller (issue 14): the CC path is planned in double
// (docs/fixed-point.md: planning stays in double), its segments are quantised to Fixed,
// CcTrajectory<Fixed> and TrackingController<Fixed> (zero-error eps-tracker, midpoint
// discretisation, 100 Hz) run against a double kinematic bicycle (RK4 at 1 kHz), next to the same
// loop in double. Pinned: every fixed step Ok with no fixed-point flag, steady-state error <= 1 mm
// and settle time (< 1 cm) within 5 % of double's (the acceptance figures), and the final
// pose within 1e-6 m of double's: the time enters through m::seconds_from_us, exact for Fixed
// (with the old static_cast<S>(t_us) * c<S>(1e-6) the clock ran 7.6e-6 fast, the steady error was
// 7.8e-5 m and the vehicle led by 2.2 mm after 60 s).
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_clothoid.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using ztrack::Fixed;
using ztrack::Status;
namespace fx = ztrack::fixed;

namespace {

constexpr std::size_t kSegments = 64;

template <class S> S from_d(double v);
template <> double from_d<double>(double v) { return v; }
template <> Fixed from_d<Fixed>(double v) { return Fixed(v); }
double to_d(double v) { return v; }
double to_d(Fixed v) { return v.to_double(); }

struct LoopFigures {
  long steps_ok = 0;
  long steps_not_ok = 0;
  std::uint32_t flags_union = 0;
  double steady_max_error_m = 0.0;  // last 5 s
  double settle_s = -1.0;           // first time after which the error stays below 1 cm
  double final_x_m = 0.0, final_y_m = 0.0;
};

template <class S>
struct Workspace {
  ztrack::planner::CcPath<S, kSegments> path;
  ztrack::trajectory::CcTrajectory<S, kSegments> trajectory;
  ztrack::app::TrackingController<S, ztrack::trajectory::CcTrajectory<S, kSegments>> app;
};

ztrack::planner::CcPlanner<double> g_planner;
ztrack::planner::CcPath<double, kSegments> g_path_d;

/// The paper's waypoints and limits (scenarios/paper.json), planned in double once.
void plan_paper_path() {
  ztrack::planner::CcLimits<double> lim{};
  lim.kappa_max_per_m = 0.2;
  lim.sigma_max_per_m2 = 0.05;
  const double pi = 3.14159265358979323846;
  const ztrack::Pose2<double> wp[3] = {{0.0, 0.0, 0.0}, {30.0, 5.0, 1.25 * pi}, {50.0, 0.0, 0.25 * pi}};
  CHECK(g_planner.configure(lim) == Status::Ok);
  CHECK(g_planner.plan_waypoints(wp, 3, g_path_d) == Status::Ok);
}

template <class S>
LoopFigures run_loop(Workspace<S>& ws) {
  ws.path.truncate(0);
  for (std::size_t i = 0; i < g_path_d.size(); ++i) {
    const auto& d = g_path_d[i];
    ztrack::planner::Segment<S> s{};
    s.type = d.type;
    s.start.x_m = from_d<S>(d.start.x_m);
    s.start.y_m = from_d<S>(d.start.y_m);
    s.start.psi_rad = from_d<S>(d.start.psi_rad);
    s.length_m = from_d<S>(d.length_m);
    s.kappa_start_per_m = from_d<S>(d.kappa_start_per_m);
    s.sigma_per_m2 = from_d<S>(d.sigma_per_m2);
    CHECK(ws.path.push(s) == Status::Ok);
  }
  fx::clear_flags();
  CHECK(ws.trajectory.build(ws.path, from_d<S>(5.0)) == Status::Ok);
  ztrack::app::ControllerParams<S> p{};
  p.controller = ztrack::app::ControllerType::ZeroErrorEps;
  p.period_us = 10000;
  p.eps.eps_m = from_d<S>(5.0);
  p.vehicle.wheelbase_m = from_d<S>(2.5);
  CHECK(ws.app.configure(p) == Status::Ok);
  CHECK(ws.app.start(ws.trajectory, 0) == Status::Ok);
  LoopFigures f;
  f.flags_union = fx::flags();

  using Idx = ztrack::model::BicycleIndex;
  ztrack::model::BicycleStateVec<double> x;
  x << -5.0, -8.0, 0.3, 1.0, 0.0;
  ztrack::model::BicycleModel<double> plant{};
  plant.wheelbase_m = 2.5;
  const double max_steer = to_d(p.vehicle.max_steer_rad);
  for (std::int64_t t_us = 0; t_us < 60000000; t_us += 10000) {
    ztrack::app::Measurement<S> m{};
    m.x_m = from_d<S>(x(Idx::x_m));
    m.y_m = from_d<S>(x(Idx::y_m));
    m.psi_rad = from_d<S>(x(Idx::psi_rad));
    m.v_m_s = from_d<S>(x(Idx::v_m_s));
    m.steer_rad = from_d<S>(x(Idx::phi_rad));
    fx::clear_flags();
    const ztrack::app::ControllerOutput<S> out = ws.app.step(t_us, m);
    f.flags_union |= fx::flags();
    if (out.status == Status::Ok) ++f.steps_ok; else ++f.steps_not_ok;
    // Error in double from the plant state and the controller's x_r (diag.error_m is a Fixed
    // norm(), whose squares underflow below 1.5e-5 m: quantised near zero).
    const double e = std::hypot(x(Idx::x_m) - to_d(out.diag.x_r_m.x()), x(Idx::y_m) - to_d(out.diag.x_r_m.y()));
    if (t_us >= 55000000) f.steady_max_error_m = std::fmax(f.steady_max_error_m, e);
    if (e >= 0.01) f.settle_s = -1.0; else if (f.settle_s < 0.0) f.settle_s = static_cast<double>(t_us) * 1e-6;
    plant.a_m_s2 = to_d(out.cmd.accel_m_s2);
    plant.xi_rad_s = to_d(out.cmd.steer_rate_rad_s);
    for (int i = 0; i < 10; ++i) {
      x = ztrack::model::rk4_step<double, Idx::size>(plant, x, 0.001);
      x(Idx::phi_rad) = std::fmax(-max_steer, std::fmin(max_steer, x(Idx::phi_rad)));
    }
  }
  f.final_x_m = x(Idx::x_m);
  f.final_y_m = x(Idx::y_m);
  return f;
}

Workspace<double> g_ws_d;
Workspace<Fixed> g_ws_f;

}  // namespace

TEST_GROUP(FixedClosedLoop){};

TEST(FixedClosedLoop, PaperScenarioFixedControllerDoublePlant) {
  plan_paper_path();
  const LoopFigures d = run_loop(g_ws_d);
  const LoopFigures f = run_loop(g_ws_f);
  std::printf("\n  double: ok %ld, steady max %.3e m, settle %.2f s, final (%.6f, %.6f)", d.steps_ok,
              d.steady_max_error_m, d.settle_s, d.final_x_m, d.final_y_m);
  std::printf("\n  fixed:  ok %ld, steady max %.3e m, settle %.2f s, final (%.6f, %.6f), flags %u", f.steps_ok,
              f.steady_max_error_m, f.settle_s, f.final_x_m, f.final_y_m, f.flags_union);
  LONGS_EQUAL(6000, d.steps_ok);
  LONGS_EQUAL(6000, f.steps_ok);
  LONGS_EQUAL(0, f.steps_not_ok);
  LONGS_EQUAL(0u, f.flags_union);
  CHECK(f.steady_max_error_m <= 1e-3);
  CHECK(d.settle_s > 0.0);
  CHECK(f.settle_s > 0.0);
  CHECK(std::fabs(f.settle_s - d.settle_s) <= 0.05 * d.settle_s);
  CHECK(std::hypot(f.final_x_m - d.final_x_m, f.final_y_m - d.final_y_m) <= 1e-6);
}
