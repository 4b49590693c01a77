// TEMPORARY profiling image (not committed).
#include <cmath>
#include <cstdint>
#include <new>
#include "ztrack_fw/ecu_loop.hpp"
#include "ztrack_fw/fmt.hpp"
#include "ztrack_fw/semihosting.hpp"
#include "ztrack_fw/systick.hpp"
namespace sh = ztrack_fw::semihosting;
namespace systick = ztrack_fw::systick;
using WS = ztrack_fw::PaperWorkspace<float, ztrack_fw::kPaperSegments>;
alignas(WS) unsigned char g_st[sizeof(WS)];
volatile float g_sink;
volatile float g_in = 0.7f;
template <class F> void meas(const char* name, F&& f, int n) {
  std::uint32_t tot = 0;
  for (int i = 0; i < n; ++i) {
    const std::uint32_t t0 = systick::now();
    f(i);
    const std::uint32_t t1 = systick::now();
    tot += systick::to_instructions(systick::elapsed(t0, t1));
  }
  ztrack_fw::TextBuffer<96> t;
  t.str(name).str("=").u64(tot / static_cast<std::uint32_t>(n)).ch('\n');
  sh::write0(t.c_str());
}
extern "C" int ztrack_fw_main() {
  systick::start();
  WS& ws = *new (g_st) WS{};
  const auto sc = ztrack_fw::paper_scenario<float>();
  ztrack::planner::CcLimits<float> lim{};
  lim.kappa_max_per_m = sc.kappa_max_per_m;
  lim.sigma_max_per_m2 = sc.sigma_max_per_m2;
  ws.planner.configure(lim);
  ws.planner.plan_waypoints(sc.waypoints, 3, ws.path);
  ws.trajectory.build(ws.path, sc.speed_m_s);
  meas("empty", [](int) {}, 100);
  meas("sinf", [](int i) { g_sink = std::sin(g_in + 0.01f * static_cast<float>(i)); }, 100);
  meas("cosf", [](int i) { g_sink = std::cos(g_in + 0.01f * static_cast<float>(i)); }, 100);
  meas("tanf", [](int i) { g_sink = std::tan(g_in + 0.001f * static_cast<float>(i)); }, 100);
  meas("atan2f", [](int i) { g_sink = std::atan2(g_in + 0.01f * static_cast<float>(i), 0.3f); }, 100);
  meas("fmodf_wrap", [](int i) { g_sink = ztrack::m::wrap_pi(g_in + 0.01f * static_cast<float>(i)); }, 100);
  meas("hypotf", [](int i) { g_sink = std::hypot(g_in + 0.01f * static_cast<float>(i), 0.3f); }, 100);
  meas("sqrtf", [](int i) { g_sink = std::sqrt(g_in + 0.01f * static_cast<float>(i)); }, 100);
  meas("traj_eval", [&](int i) { ztrack::ReferenceDerivatives<float> d; ws.trajectory.evaluate(0.013f * static_cast<float>(i * 7), d); g_sink = d.p_m.x(); }, 170);
  for (int disc = 0; disc < 2; ++disc) {
    ztrack::app::ControlAppParams<float> p{};
    p.controller = ztrack::app::ControllerType::ZeroErrorEps;
    p.discretisation = disc == 0 ? ztrack::app::Discretisation::Midpoint : ztrack::app::Discretisation::Zoh;
    p.period_us = sc.period_us; p.eps = sc.eps; p.vehicle = sc.vehicle;
    ws.app.configure(p);
    ws.app.start(ws.trajectory, 0);
    meas(disc == 0 ? "ctl_midpoint" : "ctl_zoh", [&](int i) {
      ztrack::app::Measurement<float> mm{};
      mm.x_m = 0.05f * static_cast<float>(i); mm.y_m = 0.1f; mm.psi_rad = 0.05f; mm.v_m_s = 5.0f; mm.steer_rad = 0.01f;
      const auto o = ws.app.step(static_cast<std::int64_t>(i) * 70000, mm); g_sink = o.cmd.accel_m_s2; }, 200);
  }
  return 0;
}
