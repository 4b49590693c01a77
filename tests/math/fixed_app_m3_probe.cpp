// Cortex-M3 compile probe (core.fixed_app_cortex_m3_no_float): the application step instantiated
// for the Q31.32 Scalar, every controller, with the 64-segment trajectory, compiled for a Cortex-M3
// without FPU; the nm check requires that the object references no floating-point helper
// (all c<Fixed>(...) constants folded at compile time). State before the closed-loop
// integration; uses the app's public configure/start/step like tests/app/cortex_m_app.cpp.
#include <cstdint>

#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_clothoid.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

using Ref = ztrack::trajectory::CcTrajectory<ztrack::Fixed, 64>;

Ref g_ref;
ztrack::app::TrackingController<ztrack::Fixed, Ref> g_app;

ztrack::Fixed zt_fixed_app_step_all(std::int64_t t_us, ztrack::Fixed x_m);
/// One configure/start/step per controller type; returns the sum of the commands.
ztrack::Fixed zt_fixed_app_step_all(std::int64_t t_us, ztrack::Fixed x_m) {
  using ztrack::Fixed;
  Fixed sum{};
  const ztrack::app::ControllerType all[] = {
      ztrack::app::ControllerType::ZeroErrorEps, ztrack::app::ControllerType::PlainEps,
      ztrack::app::ControllerType::PurePursuit, ztrack::app::ControllerType::Stanley};
  for (ztrack::app::ControllerType t : all) {
    ztrack::app::ControllerParams<Fixed> p;
    p.controller = t;
    if (g_app.configure(p) != ztrack::Status::Ok) continue;
    g_app.start(g_ref, 0);
    const ztrack::app::ControllerOutput<Fixed> o =
        g_app.step(t_us, ztrack::app::Measurement<Fixed>{x_m, Fixed{}, Fixed{}, Fixed(1), Fixed{}});
    sum += o.cmd.accel_m_s2 + o.cmd.steer_rate_rad_s + o.cmd.steer_rad;
  }
  return sum;
}
