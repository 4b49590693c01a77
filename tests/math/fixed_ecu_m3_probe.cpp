// Cortex-M3 compile probe of the whole ECU step in Q31.32 (core.fixed_ecu_cortex_m3_no_float):
// EcuApp<Fixed> with the product controller TrackingController<Fixed> over CcTrajectory<Fixed, 16>
// (receive checks, codec decode/encode of Fixed signals, pose pairing, supervisor, controller with
// trajectory evaluation, eps-trajectory, tracker and bicycle mapping, limiter, encoder), compiled
// for a Cortex-M3 without FPU with the project warnings as errors; the nm check requires that
// the object references no floating-point helper.
#include <cstddef>
#include <cstdint>

#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/can/frame.hpp"
#include "ztrack/ecu/ecu_app.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_clothoid.hpp"
#include "ztrack/math/fixed_eigen.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

namespace {
using ztrack::Fixed;
using Ref = ztrack::trajectory::CcTrajectory<Fixed, 16>;
using Ctl = ztrack::app::TrackingController<Fixed, Ref>;
using App = ztrack::ecu::EcuApp<Fixed, Ctl, Ref, ztrack::app::Measurement<Fixed>>;

Ref g_ref;
Ctl g_ctl;
App g_app{g_ctl};
}  // namespace

ztrack::Status zt_fixed_ecu_configure(const ztrack::planner::CcPath<Fixed, 16>& path);
std::size_t zt_fixed_ecu_step(std::int64_t now_us, const ztrack::can::Frame* rx, std::size_t n_rx,
                              ztrack::can::Frame* tx);

/// Builds the trajectory at 5 m/s, configures controller and ECU with their defaults, loads the trajectory.
ztrack::Status zt_fixed_ecu_configure(const ztrack::planner::CcPath<Fixed, 16>& path) {
  ztrack::Status st = g_ref.build(path, Fixed(5));
  if (st == ztrack::Status::Ok) st = g_ctl.configure(ztrack::app::ControllerParams<Fixed>{});
  if (st == ztrack::Status::Ok) st = g_app.configure(ztrack::ecu::EcuConfig<Fixed>{});
  if (st == ztrack::Status::Ok) st = g_app.load_trajectory(g_ref, 0);
  return st;
}

/// One ECU period: frames in, up to three frames out.
std::size_t zt_fixed_ecu_step(std::int64_t now_us, const ztrack::can::Frame* rx, std::size_t n_rx,
                              ztrack::can::Frame* tx) {
  return g_app.step(now_us, rx, n_rx, tx, App::kMaxTxPerStep);
}
