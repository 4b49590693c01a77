// Controller translation unit of the Cortex-M3 closed loop (include/ztrack_fw_m3/loop.hpp):
// everything in the Q31.32 Scalar, statically allocated; the nm check rejects any
// floating-point helper in this object.
#include "ztrack_fw_m3/loop.hpp"

#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_clothoid.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

namespace ztrack_fw_m3 {
namespace {

using ztrack::Fixed;
using ztrack::c;
constexpr std::size_t kSegments = 64;
using Trajectory = ztrack::trajectory::CcTrajectory<Fixed, kSegments>;

ztrack::planner::CcPlanner<Fixed> g_planner;
ztrack::planner::CcPath<Fixed, kSegments> g_path;
Trajectory g_trajectory;
ztrack::app::TrackingController<Fixed, Trajectory> g_app;

}  // namespace

int loop_setup(int& segments) {
  ztrack::fixed::clear_flags();
  ztrack::planner::CcLimits<Fixed> lim{};
  lim.kappa_max_per_m = c<Fixed>(0.2);
  lim.sigma_max_per_m2 = c<Fixed>(0.05);
  const Fixed pi = ztrack::m::pi<Fixed>();
  const ztrack::Pose2<Fixed> wp[3] = {{Fixed(0), Fixed(0), Fixed(0)},
                                      {Fixed(30), Fixed(5), c<Fixed>(1.25) * pi},
                                      {Fixed(50), Fixed(0), c<Fixed>(0.25) * pi}};
  ztrack::Status st = g_planner.configure(lim);
  if (st == ztrack::Status::Ok) st = g_planner.plan_waypoints(wp, 3, g_path);
  if (st == ztrack::Status::Ok) st = g_trajectory.build(g_path, Fixed(5));
  segments = static_cast<int>(g_path.size());
  if (st != ztrack::Status::Ok) return static_cast<int>(st);
  ztrack::app::ControllerParams<Fixed> p{};
  p.controller = ztrack::app::ControllerType::ZeroErrorEps;
  p.period_us = 10000;
  p.eps.eps_m = Fixed(5);
  p.vehicle.wheelbase_m = c<Fixed>(2.5);
  st = g_app.configure(p);
  if (st == ztrack::Status::Ok) st = g_app.start(g_trajectory, 0);
  if (st == ztrack::Status::Ok && ztrack::fixed::flags() != 0u) st = ztrack::fixed::status();
  return static_cast<int>(st);
}

LoopCommand loop_step(std::int64_t t_us, const LoopMeasurement& m) {
  ztrack::fixed::clear_flags();
  ztrack::app::Measurement<Fixed> meas{};
  meas.x_m = Fixed::from_raw(m.x_raw);
  meas.y_m = Fixed::from_raw(m.y_raw);
  meas.psi_rad = Fixed::from_raw(m.psi_raw);
  meas.v_m_s = Fixed::from_raw(m.v_raw);
  meas.steer_rad = Fixed::from_raw(m.steer_raw);
  const ztrack::app::ControllerOutput<Fixed> out = g_app.step(t_us, meas);
  LoopCommand cmd{};
  cmd.accel_raw = out.cmd.accel_m_s2.raw();
  cmd.steer_rate_raw = out.cmd.steer_rate_rad_s.raw();
  cmd.steer_raw = out.cmd.steer_rad.raw();
  cmd.error_raw = out.diag.error_m.raw();
  cmd.status = static_cast<std::uint8_t>(out.status);
  cmd.fixed_flags = ztrack::fixed::flags();
  return cmd;
}

}  // namespace ztrack_fw_m3
