// Plain test program (CppUTest's leak detector also replaces operator new): counts every
// operator new and, on glibc, every malloc/calloc/realloc while CC-Dubins legs are planned,
// a CcTrajectory is built and 100,000 evaluations/samples are taken, in double and float.
// Prints PASS or FAIL (CTest matches them).
#include <cstdio>

#include "alloc_counter.hpp"
#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

template <class S>
static bool exercise(double& checksum) {
  ztrack::planner::CcPlanner<S> planner;
  if (planner.configure({S(0.2), S(0.05)}) != ztrack::Status::Ok) return false;
  const ztrack::Pose2<S> wp[3] = {{S(0), S(0), S(0)}, {S(30), S(5), S(3.9269908)}, {S(50), S(0), S(0.7853982)}};
  ztrack::planner::CcPath<S, 32> path;
  if (planner.plan_waypoints(wp, 3, path) != ztrack::Status::Ok) return false;
  ztrack::trajectory::CcTrajectory<S, 32> trj;
  if (trj.build(path, S(5)) != ztrack::Status::Ok) return false;
  ztrack::ReferenceDerivatives<S> d;
  ztrack::trajectory::TrajectorySample<S> smp;
  for (int k = 0; k < 50000; ++k) {
    const S t = trj.duration_s() * S(k - 1000) / S(48000);
    if (trj.evaluate(t, d) != ztrack::Status::Ok) return false;
    if (trj.sample(t, smp) != ztrack::Status::Ok) return false;
    checksum += double(d.p_m.x()) + double(smp.kappa_per_m);
  }
  return true;
}

int main() {
  if (!ztrack_test::alloc_counter_self_test()) return 1;
  double checksum = 0.0;
  ztrack_test::alloc_counting_start();
  const bool ok_d = exercise<double>(checksum);
  const bool ok_f = exercise<float>(checksum);
  const long n = ztrack_test::alloc_counting_stop();
  std::printf("allocations during plan/build/evaluate: %ld (checksum %.3f)\n", n, checksum);
  const bool pass = ok_d && ok_f && n == 0;
  std::printf("%s\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
