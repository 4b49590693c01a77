// ztrack-route-plan-time: the planning time of a 16-waypoint route on the ECU
// (ecu::RoutePlanner, the work RouteNode::plan_pending() does besides the CMAC and the
// counter store): CC-Dubins legs through 16 waypoints plus the trajectory build, as received,
// with an engage-from-anywhere approach, and as a join onto a running reference, in double
// (the host ECU's trajectory, 192 segments) and float. Prints the median and the 99th percentile over
// the repetitions, in microseconds (std::chrono::steady_clock). A figure, not a test (timings
// are not pass/fail); also built for aarch64 and run under qemu-user (docs/routes.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "ztrack/ecu/route_plan.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

namespace {

using namespace ztrack;

/// 16 waypoints zig-zagging east, 25 m apart, headings alternating.
route::RouteRaw route16() {
  route::RouteRaw r{};
  r.route_id = 1;
  r.kappa_max_1e6_per_m = 200000;
  r.sigma_max_1e6_per_m2 = 50000;
  r.speed_mm_s = 5000;
  r.n_waypoints = 16;
  for (int i = 0; i < 16; ++i) {
    r.waypoints[static_cast<std::size_t>(i)] =
        route::WaypointRaw{25000 * i, (i % 2) * 8000, static_cast<std::int16_t>((i % 2) ? -3000 : 3000), 0, 0};
  }
  return r;
}

template <class S, std::size_t N>
int run(const char* name, int reps) {
  using Traj = trajectory::CcTrajectory<S, N, trajectory::profile_capacity(N)>;
  auto pl = std::make_unique<ecu::RoutePlanner<S, Traj>>();
  auto a = std::make_unique<Traj>();
  auto b = std::make_unique<Traj>();
  if (pl->configure(ecu::RoutePlanConfig<S>{}) != Status::Ok) return 1;
  const route::RouteRaw r = route16();
  ecu::PlannedRoute<S> info;
  const Pose2<S> off{S(0), S(-20), S(1.5)};
  if (pl->plan(r, nullptr, *a, info) != route::RouteResult::Accepted) return 1;
  const auto time_us = [&](auto&& f) {
    std::vector<double> t(static_cast<std::size_t>(reps));
    for (int k = 0; k < reps; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const route::RouteResult res = f(k);
      const auto t1 = std::chrono::steady_clock::now();
      if (res != route::RouteResult::Accepted) std::abort();
      t[static_cast<std::size_t>(k)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    }
    std::sort(t.begin(), t.end());
    return std::pair<double, double>{t[t.size() / 2], t[t.size() * 99 / 100]};
  };
  const auto as_received = time_us([&](int) { return pl->plan(r, nullptr, *b, info); });
  const std::size_t segs = b->size();
  const auto approach = time_us([&](int) { return pl->plan(r, &off, *b, info); });
  const auto join = time_us([&](int k) { return pl->plan_join(*a, S(1) + S(0.01) * S(k % 100), r, *b, info); });
  std::printf("%s: 16 waypoints, %zu segments, %.1f m: as received median %.1f us (p99 %.1f), with approach %.1f (%.1f), "
              "join while tracking %.1f (%.1f), %d repetitions\n",
              name, segs, static_cast<double>(a->length_m()), as_received.first, as_received.second, approach.first,
              approach.second, join.first, join.second, reps);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 2000;
  if (reps < 1) return 2;
  return run<double, 192>("double", reps) | run<float, 192>("float", reps);
}
