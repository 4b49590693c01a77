// Plain test program (not CppUTest, whose leak detector replaces operator new): counts every
// operator new and, on glibc, every malloc/calloc/realloc, and fails if any happens during
// 10,000 control steps of ZeroErrorTracker + map_to_bicycle and PlainEpsTracker, in double
// and float, with the RK4 plant in the loop.
#include <cstdio>

#include "alloc_counter.hpp"
#include "ztrack/control/eps_tracker.hpp"
#include "ztrack/model/bicycle.hpp"
#include "ztrack/model/rk4.hpp"
#include "ztrack/model/unicycle.hpp"
#include "ztrack/reference/analytic.hpp"

namespace {

using namespace ztrack;

template <class S>
long control_loop_allocations(long steps, double& err_out) {
  control::ZeroErrorTracker<S> zero;
  control::PlainEpsTracker<S> plain;
  if (zero.configure({S(5), S(4), S(4), S(0.1)}) != Status::Ok) return -1;
  if (plain.configure({S(1), S(4), S(4), S(0.1)}) != Status::Ok) return -1;
  const reference::LemniscateReference<S> ref(Vec2<S>(S(0), S(0)), S(25), S(0.15));
  const control::BicycleParams<S> bp{S(2.5), S(0.5), S(0.7), S(2)};
  const S dt = S(0.01);
  model::BicycleStateVec<S> xb;
  xb << S(3), S(-2), S(0.5), S(0), S(0);
  model::UnicycleStateVec<S> xu;
  xu << S(-2), S(2), S(0.2), S(1), S(0);
  ztrack_test::alloc_counting_start();
  for (long k = 0; k < steps; ++k) {
    const S t = S(k) * dt;
    const control::VehicleState<S> vb = control::bicycle_vehicle_state<S>(xb(0), xb(1), xb(2), xb(3),
                                                                           xb(4), bp.wheelbase_m);
    const control::TrackerOutput<S> o = zero.step(ref, t, vb);
    const control::BicycleCommand<S> c = control::map_to_bicycle<S>(o, vb, bp);
    xb = model::rk4_step<S, 5>(model::BicycleModel<S>{bp.wheelbase_m, c.a_m_s2, c.xi_rad_s}, xb, dt);
    const control::VehicleState<S> vu{xu(0), xu(1), xu(2), xu(3), xu(4), S(0)};
    const control::TrackerOutput<S> p = plain.step(ref, t, vu);
    xu = model::rk4_step<S, 5>(model::UnicycleModel<S>{p.a_m_s2, p.alpha_rad_s2}, xu, dt);
  }
  const long allocations = ztrack_test::alloc_counting_stop();
  ReferenceDerivatives<S> d;
  ref.evaluate(S(steps) * dt, d);
  err_out = double((Vec2<S>(xb(0), xb(1)) - d.p_m).norm());
  return allocations;
}

}  // namespace

int main() {
  // The counter must see a real allocation, or a pass below would mean nothing.
  if (!ztrack_test::alloc_counter_self_test()) return 1;
  double err_d = 0, err_f = 0;
  const long n_d = control_loop_allocations<double>(10000, err_d);
  const long n_f = control_loop_allocations<float>(10000, err_f);
  std::printf("allocations during 10000 control steps: double %ld, float %ld "
              "(bicycle tracking error after 100 s: %.3e m double, %.3e m float)\n",
              n_d, n_f, err_d, err_f);
  if (n_d != 0 || n_f != 0) {
    std::printf("FAIL: heap allocation inside the control loop\n");
    return 1;
  }
  if (!(err_d < 1e-3) || !(err_f < 1e-3)) {
    std::printf("FAIL: the loop under test did not track (error above 1e-3 m)\n");
    return 1;
  }
  std::printf("PASS\n");
  return 0;
}
