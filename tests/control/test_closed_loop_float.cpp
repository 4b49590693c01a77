// The closed-loop cases of test_closed_loop.cpp with the tracker in Scalar = float (plant
// and error measurement in double). Float resolution of ~100 m positions and of t limits
// the continuous case; stated tolerances:
//   zero-error: < 1e-4 m continuous (measured <= 2e-5 m), < 1e-3 m at 100 Hz ZOH
//   plain: | |x - x_r| - eps | < 1e-3 m
#include "closed_loop_checks.hpp"

using namespace cl;

TEST_GROUP(ClosedLoopFloat){};

static const Suite kFloat{1e-4, 1e-3, "float"};  // tol_cont_m, tol_zoh_m

// ZeroError{Unicycle,Bicycle}{Line,Circle,Cosine,Lemniscate}: eps = 5 m and 1 m.
ZT_CL_ZERO_ERROR_TESTS(ClosedLoopFloat, float, kFloat, Unicycle)
ZT_CL_ZERO_ERROR_TESTS(ClosedLoopFloat, float, kFloat, Bicycle)

TEST(ClosedLoopFloat, PlainEpsTrackingErrorConvergesToEps) {
  const double eps_m[] = {5.0};
  check_plain_all_references<float>(kFloat, eps_m, 1e-3);
}

// BicycleStartingAtRestConverges{Line,Circle,Cosine,Lemniscate}.
ZT_CL_FROM_REST_TESTS(ClosedLoopFloat, float, kFloat)

ZT_CL_BOTH_TURNS_TEST(ClosedLoopFloat, float, kFloat, Circle)
