// Plain test program (not CppUTest, whose leak detector replaces operator new): counts every
// operator new and malloc while CcRsPlanner plans 2,000 random queries in double and float, and
// fails on any allocation or planning failure.
#include <cstdio>

#include "alloc_counter.hpp"
#include "pose_helpers.hpp"
#include "ztrack/planner/cc_reeds_shepp.hpp"

namespace {

template <class S>
long planning_allocations(int queries, int& failures, int& cusps) {
  ztrack::planner::CcRsPlanner<S> planner;
  if (planner.configure({S(0.2), S(0.05)}) != ztrack::Status::Ok) return -1;
  ztrack_test::RandomPoses poses(99, 20.0);
  ztrack::Pose2<S> q[2 * 2000];
  for (int i = 0; i < 2 * queries; ++i) q[i] = poses.next<S>();
  failures = 0;
  cusps = 0;
  ztrack_test::alloc_counting_start();
  for (int i = 0; i < queries; ++i) {
    ztrack::planner::CcPath<S, 16> path;
    if (planner.plan(q[2 * i], q[2 * i + 1], path) != ztrack::Status::Ok) ++failures;
    for (std::size_t j = 1; j < path.size(); ++j) cusps += path[j].direction != path[j - 1].direction ? 1 : 0;
  }
  return ztrack_test::alloc_counting_stop();
}

}  // namespace

int main() {
  if (!ztrack_test::alloc_counter_self_test()) return 1;
  int fd = 0, ff = 0, cd = 0, cf = 0;
  const long n_d = planning_allocations<double>(2000, fd, cd);
  const long n_f = planning_allocations<float>(2000, ff, cf);
  std::printf("allocations during 2000 CC-Reeds-Shepp queries: double %ld, float %ld (failures %d / %d, cusps %d / %d)\n",
              n_d, n_f, fd, ff, cd, cf);
  if (n_d != 0 || n_f != 0 || fd != 0 || ff != 0 || cd == 0 || cf == 0) {
    std::printf("FAIL\n");
    return 1;
  }
  std::printf("PASS\n");
  return 0;
}
