// Controller translation unit of the Cortex-M3 closed loop (include/ztrack_fw_m3/loop.hpp):
// the trajectory and TrackingController in the Q31.32 Scalar, statically allocated, over the
// paper's path linked as a constant table (planned in double on the host at generation time:
// include/ztrack_fw_m3/paper_path_table.hpp; no planner in the image). The nm check rejects
// any floating-point helper in this object.
#include "ztrack_fw_m3/loop.hpp"

#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_clothoid.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"
#include "ztrack_fw_m3/paper_path_table.hpp"

namespace ztrack_fw_m3 {
namespace {

using ztrack::Fixed;
using ztrack::c;
/// Capacity of the trajectory: the paper's 12 segments fit (a larger table is refused at setup).
constexpr std::size_t kSegments = 16;
static_assert(kPaperPathSegments <= kSegments, "the generated path fits the trajectory");
using Trajectory = ztrack::trajectory::CcTrajectory<Fixed, kSegments>;

Trajectory g_trajectory;
ztrack::app::TrackingController<Fixed, Trajectory> g_app;

}  // namespace

int loop_setup(int& segments) {
  ztrack::fixed::clear_flags();
  ztrack::planner::CcPath<Fixed, kSegments> path;
  ztrack::Status st = ztrack::Status::Ok;
  for (std::size_t i = 0; i < kPaperPathSegments && st == ztrack::Status::Ok; ++i) {
    const PathTableRow& r = kPaperPath[i];
    ztrack::planner::Segment<Fixed> g;
    g.type = static_cast<ztrack::planner::SegmentType>(r.type);
    g.direction = r.direction;
    g.start = ztrack::Pose2<Fixed>{Fixed::from_raw(r.x_raw), Fixed::from_raw(r.y_raw), Fixed::from_raw(r.psi_raw)};
    g.length_m = Fixed::from_raw(r.length_raw);
    g.kappa_start_per_m = Fixed::from_raw(r.kappa_raw);
    g.sigma_per_m2 = Fixed::from_raw(r.sigma_raw);
    st = path.push(g);
  }
  if (st == ztrack::Status::Ok) st = g_trajectory.build(path, Fixed::from_raw(kPaperSpeedRaw));
  segments = static_cast<int>(path.size());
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
