// The closed-loop cases of test_closed_loop.cpp with the tracker in Scalar = float (plant
// and error measurement in double). Float resolution of ~100 m positions and of t limits
// the continuous case; stated tolerances:
//   zero-error: < 1e-4 m continuous (measured <= 2e-5 m), < 1e-3 m at 100 Hz ZOH
//   plain: | |x - x_r| - eps | < 1e-3 m
#include "closed_loop_checks.hpp"

using namespace cl;

TEST_GROUP(ClosedLoopFloat){};

static const double kCont = 1e-4, kZoh = 1e-3;

static void zero_error_both_eps(RefKind k, Plant p) {
  check_zero_error<float>(k, p, 5.0, kCont, kZoh, "float");
  check_zero_error<float>(k, p, 1.0, kCont, kZoh, "float");
}

TEST(ClosedLoopFloat, ZeroErrorUnicycleLine) { zero_error_both_eps(RefKind::Line, Plant::Unicycle); }
TEST(ClosedLoopFloat, ZeroErrorUnicycleCircle) { zero_error_both_eps(RefKind::Circle, Plant::Unicycle); }
TEST(ClosedLoopFloat, ZeroErrorUnicycleCosine) { zero_error_both_eps(RefKind::Cosine, Plant::Unicycle); }
TEST(ClosedLoopFloat, ZeroErrorUnicycleLemniscate) {
  zero_error_both_eps(RefKind::Lemniscate, Plant::Unicycle);
}
TEST(ClosedLoopFloat, ZeroErrorBicycleLine) { zero_error_both_eps(RefKind::Line, Plant::Bicycle); }
TEST(ClosedLoopFloat, ZeroErrorBicycleCircle) { zero_error_both_eps(RefKind::Circle, Plant::Bicycle); }
TEST(ClosedLoopFloat, ZeroErrorBicycleCosine) { zero_error_both_eps(RefKind::Cosine, Plant::Bicycle); }
TEST(ClosedLoopFloat, ZeroErrorBicycleLemniscate) {
  zero_error_both_eps(RefKind::Lemniscate, Plant::Bicycle);
}

TEST(ClosedLoopFloat, PlainEpsTrackingErrorConvergesToEps) {
  const RefKind ks[] = {RefKind::Line, RefKind::Circle, RefKind::Cosine, RefKind::Lemniscate};
  for (RefKind k : ks) check_plain<float>(k, 5.0, 1e-3, "float");
}

TEST(ClosedLoopFloat, BicycleStartingAtRestConvergesLine) {
  check_bicycle_from_rest<float>(RefKind::Line, 5.0, kCont, kZoh, "float");
}
TEST(ClosedLoopFloat, BicycleStartingAtRestConvergesCircle) {
  check_bicycle_from_rest<float>(RefKind::Circle, 5.0, kCont, kZoh, "float");
}
TEST(ClosedLoopFloat, BicycleStartingAtRestConvergesCosine) {
  check_bicycle_from_rest<float>(RefKind::Cosine, 5.0, kCont, kZoh, "float");
}
TEST(ClosedLoopFloat, BicycleStartingAtRestConvergesLemniscate) {
  check_bicycle_from_rest<float>(RefKind::Lemniscate, 5.0, kCont, kZoh, "float");
}

TEST(ClosedLoopFloat, BicycleFromRestBothTurnDirectionsCircle) {
  check_bicycle_from_rest_both_turns<float>(RefKind::Circle, 5.0, kCont, kZoh, "float");
}
