// Google Benchmark: one CC-Dubins query and one CC-Reeds-Shepp query over the same precomputed
// set of random queries (cycled), and one CcTrajectory evaluation at random times, for double
// and float.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "pose_helpers.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/planner/cc_reeds_shepp.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

namespace {

constexpr std::size_t kCap = 16;
constexpr std::size_t kQueries = 4096;  // power of two: cheap cycling

template <class S>
struct Query {
  ztrack::Pose2<S> a, b;
};

template <class S>
std::vector<Query<S>> make_queries(double kappa_max) {
  ztrack_test::RandomPoses poses(42, 4.0 / kappa_max);
  std::vector<Query<S>> q(kQueries);
  for (auto& e : q) {
    e.a = poses.next<S>();
    e.b = poses.next<S>();
  }
  return q;
}

template <class S>
void BM_CcDubinsQuery(benchmark::State& state) {
  ztrack::planner::CcPlanner<S> planner;
  if (planner.configure({S(0.2), S(0.05)}) != ztrack::Status::Ok) {
    state.SkipWithError("configure failed");
    return;
  }
  const std::vector<Query<S>> q = make_queries<S>(0.2);
  ztrack::planner::CcPath<S, kCap> path;
  std::size_t i = 0, failures = 0;
  for (auto _ : state) {
    path.clear();
    const Query<S>& e = q[i++ & (kQueries - 1)];
    if (planner.plan(e.a, e.b, path) != ztrack::Status::Ok) ++failures;
    benchmark::DoNotOptimize(path);
  }
  state.counters["failures"] = double(failures);
}

template <class S>
void BM_CcReedsSheppQuery(benchmark::State& state) {
  ztrack::planner::CcRsPlanner<S> planner;
  if (planner.configure({S(0.2), S(0.05)}) != ztrack::Status::Ok) {
    state.SkipWithError("configure failed");
    return;
  }
  const std::vector<Query<S>> q = make_queries<S>(0.2);
  ztrack::planner::CcPath<S, kCap> path;
  std::size_t i = 0, failures = 0;
  for (auto _ : state) {
    path.clear();
    const Query<S>& e = q[i++ & (kQueries - 1)];
    if (planner.plan(e.a, e.b, path) != ztrack::Status::Ok) ++failures;
    benchmark::DoNotOptimize(path);
  }
  state.counters["failures"] = double(failures);
}

template <class S>
void BM_TrajectoryEvaluate(benchmark::State& state) {
  ztrack::planner::CcPlanner<S> planner;
  if (planner.configure({S(0.2), S(0.05)}) != ztrack::Status::Ok) {
    state.SkipWithError("configure failed");
    return;
  }
  // The paper's three waypoints (sec:Simulation-Results).
  const ztrack::Pose2<S> wp[3] = {{S(0), S(0), S(0)},
                                  {S(30), S(5), S(5.0 * M_PI / 4.0)},
                                  {S(50), S(0), S(M_PI / 4.0)}};
  ztrack::planner::CcPath<S, 2 * kCap> path;
  ztrack::trajectory::CcTrajectory<S, 2 * kCap> trj;
  if (planner.plan_waypoints(wp, 3, path) != ztrack::Status::Ok || trj.build(path, S(5)) != ztrack::Status::Ok) {
    state.SkipWithError("plan/build failed");
    return;
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> tt(0.0, double(trj.duration_s()));
  std::vector<S> times(kQueries);
  for (auto& t : times) t = S(tt(rng));
  ztrack::ReferenceDerivatives<S> d;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(trj.evaluate(times[i++ & (kQueries - 1)], d));
    benchmark::DoNotOptimize(d);
  }
}

BENCHMARK_TEMPLATE(BM_CcDubinsQuery, double);
BENCHMARK_TEMPLATE(BM_CcDubinsQuery, float);
BENCHMARK_TEMPLATE(BM_CcReedsSheppQuery, double);
BENCHMARK_TEMPLATE(BM_CcReedsSheppQuery, float);
BENCHMARK_TEMPLATE(BM_TrajectoryEvaluate, double);
BENCHMARK_TEMPLATE(BM_TrajectoryEvaluate, float);

}  // namespace

BENCHMARK_MAIN();
