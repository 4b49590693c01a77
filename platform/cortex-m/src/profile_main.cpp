// ztrack-fw-profile: instructions per call, on the Cortex-M4F, of the parts the control step
// is made of (SysTick under -icount shift=10, ztrack_fw/systick.hpp): float libm calls, one
// CC-trajectory sample, flat states + eps-trajectory, one zero-error tracker evaluation, one
// RK4 step of the bicycle, and TrackingController::step with the midpoint and the sample-and-hold
// law, on the paper's path. Each figure is the mean over the calls listed (inputs varied so
// the branches of the paper's path are sampled). Where the 7.5 k instructions of the
// midpoint step go (docs/cross-compilation.md, "ztrack-fw-ecu").
#include <cmath>
#include <cstdint>
#include <new>

#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/control/eps_trajectory.hpp"
#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack_fw/fmt.hpp"
#include "ztrack_fw/paper_loop.hpp"
#include "ztrack_fw/semihosting.hpp"
#include "ztrack_fw/systick.hpp"

namespace {

namespace sh = ztrack_fw::semihosting;
namespace systick = ztrack_fw::systick;
using Workspace = ztrack_fw::PaperWorkspace<float, ztrack_fw::kPaperSegments>;
alignas(Workspace) unsigned char g_ws_storage[sizeof(Workspace)];
ztrack::control::ZeroErrorTracker<float> g_tracker;
volatile float g_sink;         // results land here, so the calls are not optimised away
volatile float g_base = 0.7f;  // inputs start here, so they are not constants

/// Prints "name=mean instructions per call" of f(i) over i = 0..n-1.
template <class F>
void measure(const char* name, F&& f, int n) {
  std::uint32_t total = 0;
  for (int i = 0; i < n; ++i) {
    const std::uint32_t t0 = systick::now();
    f(i);
    total += systick::to_instructions(systick::elapsed(t0, systick::now()));
  }
  ztrack_fw::TextBuffer<96> t;
  t.str("instr_").str(name).ch('=').u64(total / static_cast<std::uint32_t>(n)).ch('\n');
  sh::write0(t.c_str());
}

float arg(int i, float step) { return g_base + step * static_cast<float>(i); }

}  // namespace

extern "C" int ztrack_fw_main() {
  sh::write0("ztrack-fw-profile: instructions per call on the Cortex-M4F (mps2-an386)\n");
  systick::start();
  Workspace& ws = *new (g_ws_storage) Workspace{};
  const ztrack_fw::PaperScenario<float> sc = ztrack_fw::paper_scenario<float>();
  ztrack::planner::CcLimits<float> lim{};
  lim.kappa_max_per_m = sc.kappa_max_per_m;
  lim.sigma_max_per_m2 = sc.sigma_max_per_m2;
  if (ws.planner.configure(lim) != ztrack::Status::Ok || ws.planner.plan_waypoints(sc.waypoints, sc.waypoint_count, ws.path) != ztrack::Status::Ok ||
      ws.trajectory.build(ws.path, sc.speed_m_s) != ztrack::Status::Ok) {
    sh::write0("planning failed\n");
    return 1;
  }
  const float dur_s = ws.trajectory.duration_s();
  measure("empty", [](int) {}, 100);
  measure("sinf", [](int i) { g_sink = std::sin(arg(i, 0.01f)); }, 100);
  measure("cosf", [](int i) { g_sink = std::cos(arg(i, 0.01f)); }, 100);
  measure("tanf", [](int i) { g_sink = std::tan(arg(i, 0.001f)); }, 100);
  measure("atan2f", [](int i) { g_sink = std::atan2(arg(i, 0.01f), 0.3f); }, 100);
  // The seam's float versions (math/float_trig.hpp), same arguments.
  measure("m_sin", [](int i) { g_sink = ztrack::m::sin(arg(i, 0.01f)); }, 100);
  measure("m_cos", [](int i) { g_sink = ztrack::m::cos(arg(i, 0.01f)); }, 100);
  measure("m_sincos", [](int i) {
    float s, c;
    ztrack::m::sincos(arg(i, 0.01f), s, c);
    g_sink = s + c; }, 100);
  measure("m_tan", [](int i) { g_sink = ztrack::m::tan(arg(i, 0.001f)); }, 100);
  measure("m_atan2", [](int i) { g_sink = ztrack::m::atan2(arg(i, 0.01f), 0.3f); }, 100);
  measure("hypotf", [](int i) { g_sink = std::hypot(arg(i, 0.01f), 0.3f); }, 100);
  measure("wrap_pi", [](int i) { g_sink = ztrack::m::wrap_pi(arg(i, 0.05f)); }, 100);
  // On the path (0 .. duration): its lines, arcs and clothoids.
  measure("trajectory_sample", [&](int i) {
    ztrack::ReferenceDerivatives<float> d;
    ws.trajectory.evaluate(dur_s * static_cast<float>(i) / 170.0f, d);
    g_sink = d.p_m.x(); }, 170);
  measure("sample_flat_states_eps_trajectory", [&](int i) {
    ztrack::ReferenceDerivatives<float> d;
    ws.trajectory.evaluate(dur_s * static_cast<float>(i) / 170.0f, d);
    ztrack::control::FlatStates<float> f;
    ztrack::control::EpsTrajectoryPoint<float> e;
    ztrack::control::eps_trajectory<float>(d, sc.controller.eps.eps_m, sc.controller.eps.v_min_ref_m_s, f, e);
    g_sink = e.q_m.x(); }, 170);
  const auto& eps = sc.controller.eps;
  ztrack::control::EpsTrackerParams<float> ep{eps.eps_m, eps.k_p, eps.k_d, eps.v_min_ref_m_s};
  g_tracker.configure(ep);
  measure("tracker_evaluation", [&](int i) {
    ztrack::control::VehicleState<float> x{};
    x.x_m = arg(i, 0.2f);
    x.y_m = 0.1f;
    x.psi_rad = 0.05f;
    x.v_m_s = 5.0f;
    x.phi_rad = 0.01f;
    x.omega_rad_s = 0.02f;
    g_sink = g_tracker.step(ws.trajectory, dur_s * static_cast<float>(i) / 170.0f, x).a_m_s2; }, 170);
  measure("bicycle_rk4_step", [](int i) {
    ztrack::model::BicycleStateVec<float> x;
    x << 1.0f, 2.0f, arg(i, 0.01f), 5.0f, 0.02f;
    const ztrack::model::BicycleModel<float> f{2.5f, 0.1f, 0.2f};
    g_sink = ztrack::model::rk4_step<float, 5>(f, x, 0.005f)(0); }, 100);
  for (int law = 0; law < 2; ++law) {
    ztrack::app::ControllerParams<float> p = sc.controller;
    p.discretisation = law == 0 ? ztrack::app::Discretisation::Midpoint : ztrack::app::Discretisation::Zoh;
    if (ws.app.configure(p) != ztrack::Status::Ok || ws.app.start(ws.trajectory, 0) != ztrack::Status::Ok) return 1;
    measure(law == 0 ? "control_step_midpoint" : "control_step_zoh", [&](int i) {
      ztrack::app::Measurement<float> mm{};
      mm.x_m = arg(i, 0.05f);
      mm.y_m = 0.1f;
      mm.psi_rad = 0.05f;
      mm.v_m_s = 5.0f;
      mm.steer_rad = 0.01f;
      g_sink = ws.app.step(static_cast<std::int64_t>(i) * 70000, mm).cmd.accel_m_s2; }, 200);
  }
  return 0;
}
