// The closed-loop cases of test_closed_loop.cpp with the tracker in Scalar = Fixed (Q31.32;
// plant and error measurement in double, the measurement rounded to Fixed once per field and
// the command converted back with m::convert). Stated tolerances:
//   zero-error: < 1e-6 m continuous, < 1e-3 m at 100 Hz ZOH
//   plain: | |x - x_r| - eps | < 1e-3 m
// Derivation: Fixed rounds absolutely, ulp 2^-32 = 2.3e-10 (float: 6e-6 m at the references'
// 100 m). The references' parameters are rounded once to Fixed (0.5 ulp each), and the error is
// measured against the double reference, so at t = 100 s a frequency off by 0.5 ulp moves the
// reference by 0.5 ulp * t * amplitude <= 1.2e-10 * 100 * 25 m = 2.9e-7 m (lemniscate a = 25 m,
// circle r = 20 m: 2.3e-7 m). The tracker's own rounding (a few hundred ulp of acceleration,
// divided by k_p = 4) adds ~1e-8 m. So the continuous tail error is <= 3e-7 m (measured: circle
// 9.3e-8, cosine 4.6e-8, lemniscate 2.2e-7, line 2.1e-10 m) and the tolerance is double's 1e-6 m.
// The 100 Hz ZOH bound is the discretisation's, not the Scalar's: the same 1e-3 m as for double
// and float (measured <= 5.9e-4 m, lemniscate, as double's).
#include "closed_loop_checks.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"

using namespace cl;
using ztrack::Fixed;

TEST_GROUP(ClosedLoopFixed){};

static const Suite kFixed{1e-6, 1e-3, "fixed"};  // tol_cont_m, tol_zoh_m

// ZeroError{Unicycle,Bicycle}{Line,Circle,Cosine,Lemniscate}: eps = 5 m and 1 m.
ZT_CL_ZERO_ERROR_TESTS(ClosedLoopFixed, Fixed, kFixed, Unicycle)
ZT_CL_ZERO_ERROR_TESTS(ClosedLoopFixed, Fixed, kFixed, Bicycle)

TEST(ClosedLoopFixed, PlainEpsTrackingErrorConvergesToEps) {
  const double eps_m[] = {5.0};
  check_plain_all_references<Fixed>(kFixed, eps_m, 1e-3);
}

// BicycleStartingAtRestConverges{Line,Circle,Cosine,Lemniscate}.
ZT_CL_FROM_REST_TESTS(ClosedLoopFixed, Fixed, kFixed)

ZT_CL_BOTH_TURNS_TEST(ClosedLoopFixed, Fixed, kFixed, Circle)
