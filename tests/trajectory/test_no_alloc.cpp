// Plain test program (CppUTest's leak detector also replaces operator new): counts every
// operator new and, on glibc, every malloc/calloc/realloc while CC-Dubins legs are planned,
// a CcTrajectory is built and 100,000 evaluations/samples are taken, in double and float.
// Prints PASS or FAIL (CTest matches them).
#include <cstdio>
#include <cstdlib>
#include <new>

#include "ztrack/planner/cc_dubins.hpp"
#include "ztrack/trajectory/cc_trajectory.hpp"

namespace {
volatile long g_allocations = 0;
volatile bool g_counting = false;
void count_allocation() {
  if (g_counting) g_allocations = g_allocations + 1;
}
}  // namespace

#if defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t n) {
  count_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  count_allocation();
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  count_allocation();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
#endif

void* operator new(std::size_t n) {
  count_allocation();
  void* p = std::malloc(n ? n : 1);
  if (!p) std::abort();
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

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
  double checksum = 0.0;
  g_counting = true;
  const bool ok_d = exercise<double>(checksum);
  const bool ok_f = exercise<float>(checksum);
  g_counting = false;
  const long n = g_allocations;
  std::printf("allocations during plan/build/evaluate: %ld (checksum %.3f)\n", n, checksum);
  const bool pass = ok_d && ok_f && n == 0;
  std::printf("%s\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
