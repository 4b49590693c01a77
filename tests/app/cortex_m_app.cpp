// Cortex-M4F compile of the application step in float, every controller: compiled by
// check_cortex_m.cmake with -fno-exceptions -fno-rtti and inspected with nm.
#include <cstdint>

#include "ztrack/eval/any_controller.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

using Ref = ztrack::trajectory::CcTrajectory<float, 64>;

Ref g_ref;
ztrack::eval::AnyController<float, Ref> g_app;

/// One configure/start/step per controller type; returns the sum of the commands.
float zt_app_step_all(std::int64_t t_us, float x_m) {
  float sum = 0.0f;
  const ztrack::app::ControllerType all[] = {
      ztrack::app::ControllerType::ZeroErrorEps, ztrack::app::ControllerType::PlainEps,
      ztrack::app::ControllerType::PurePursuit, ztrack::app::ControllerType::Stanley};
  for (ztrack::app::ControllerType t : all) {
    ztrack::app::ControllerParams<float> p;
    p.controller = t;
    if (g_app.configure(p) != ztrack::Status::Ok) continue;
    g_app.start(g_ref, 0);
    const ztrack::app::ControllerOutput<float> o =
        g_app.step(t_us, ztrack::app::Measurement<float>{x_m, 0.0f, 0.0f, 1.0f, 0.0f});
    sum += o.cmd.accel_m_s2 + o.cmd.steer_rate_rad_s + o.cmd.steer_rad;
  }
  return sum;
}
