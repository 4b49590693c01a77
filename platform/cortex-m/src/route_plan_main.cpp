// ztrack-fw-route-plan: instructions the ECU's route planning (ecu::RoutePlanner, float, 192
// segments) takes on the Cortex-M4F for a 16-waypoint route: as received, with an
// engage-from-anywhere approach, and as a join onto a running reference (the work of
// RouteNode::plan_pending() besides the CMAC and the counter store; docs/routes.md). Under
// run-qemu.sh's -icount shift=10 every instruction is 1024 ns of virtual time: the 2-waypoint
// plan is counted with SysTick on the processor clock (25.6 ticks per instruction, the 24-bit
// counter is too short for 16 waypoints), the others with SysTick on the 1 MHz external
// reference clock (1.024 ticks per instruction, calibrated against the first).
#include <cstdint>
#include "ztrack/ecu/route_plan.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"
#include "ztrack_fw/fmt.hpp"
#include "ztrack_fw/semihosting.hpp"
#include "ztrack_fw/systick.hpp"

namespace {
using namespace ztrack;
using Traj = trajectory::CcTrajectory<float, 192>;
ecu::RoutePlanner<float, Traj> g_pl;
Traj g_a, g_b;
volatile std::uint32_t g_sink;

/// n waypoints zig-zagging east, 25 m apart (tests/ecu/route_plan_time.cpp's route).
route::RouteRaw route_n(int n) {
  route::RouteRaw r{};
  r.route_id = 1;
  r.kappa_max_1e6_per_m = 200000;
  r.sigma_max_1e6_per_m2 = 50000;
  r.speed_mm_s = 5000;
  r.n_waypoints = static_cast<std::uint8_t>(n);
  for (int i = 0; i < n; ++i) {
    r.waypoints[static_cast<std::size_t>(i)] =
        route::WaypointRaw{25000 * i, (i % 2) * 8000, static_cast<std::int16_t>((i % 2) ? -3000 : 3000), 0, 0};
  }
  return r;
}

/// SysTick's control and status register.
inline volatile std::uint32_t& csr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000E010u); }

/// Prints "key=value".
void line(const char* k, std::uint32_t v) {
  ztrack_fw::TextBuffer<96> t;
  t.str(k).str("=").u64(v).str("\n");
  ztrack_fw::semihosting::write0(t.c_str());
}
}  // namespace

extern "C" int ztrack_fw_main() {
  namespace st = ztrack_fw::systick;
  if (g_pl.configure(ecu::RoutePlanConfig<float>{}) != Status::Ok) ztrack_fw::semihosting::exit(1);
  ecu::PlannedRoute<float> info;
  // processor clock (25.6 ticks per instruction), 2 waypoints: fits the 24-bit counter
  st::start();
  std::uint32_t t0 = st::now();
  route::RouteResult r2 = g_pl.plan(route_n(2), nullptr, g_b, info);
  std::uint32_t t1 = st::now();
  line("instr_2wp_cpuclk", st::to_instructions(st::elapsed(t0, t1)));
  // external reference clock for the same and for 16 waypoints (calibrated against the above)
  csr() = 0u;
  *reinterpret_cast<volatile std::uint32_t*>(0xE000E014u) = st::kReload;
  *reinterpret_cast<volatile std::uint32_t*>(0xE000E018u) = 0u;
  csr() = 1u;  // ENABLE, CLKSOURCE = external reference
  t0 = st::now();
  r2 = g_pl.plan(route_n(2), nullptr, g_b, info);
  t1 = st::now();
  line("ext_ticks_2wp", st::elapsed(t0, t1));
  t0 = st::now();
  const route::RouteResult r16 = g_pl.plan(route_n(16), nullptr, g_a, info);
  t1 = st::now();
  line("ext_ticks_16wp", st::elapsed(t0, t1));
  line("segments_16wp", static_cast<std::uint32_t>(g_a.size()));
  const Pose2<float> off{0.0f, -20.0f, 1.5f};
  t0 = st::now();
  const route::RouteResult ra = g_pl.plan(route_n(16), &off, g_b, info);
  t1 = st::now();
  line("ext_ticks_16wp_approach", st::elapsed(t0, t1));
  t0 = st::now();
  const route::RouteResult rj = g_pl.plan_join(g_a, 1.0f, route_n(16), g_b, info);
  t1 = st::now();
  line("ext_ticks_16wp_join", st::elapsed(t0, t1));
  g_sink = static_cast<std::uint32_t>(r2) + static_cast<std::uint32_t>(r16) + static_cast<std::uint32_t>(ra) +
           static_cast<std::uint32_t>(rj);
  line("results", g_sink);  // 0: every planning ACCEPTED
  ztrack_fw::semihosting::exit(g_sink == 0 ? 0 : 1);
}
