// The closed-loop cases of test_closed_loop.cpp with the tracker in Scalar = float (plant
// and error measurement in double). Float resolution of ~100 m positions and of t limits
// the continuous case; stated tolerances:
//   zero-error: < 1e-4 m continuous (measured <= 2e-5 m), < 1e-3 m at 100 Hz ZOH
//   plain: | |x - x_r| - eps | < 1e-3 m
#include "closed_loop_checks.hpp"

using namespace cl;

TEST_GROUP(ClosedLoopFloat){};

static const double kCont = 1e-4, kZoh = 1e-3;

TEST(ClosedLoopFloat, ZeroErrorUnicycleAllReferences) {
  const RefKind ks[] = {RefKind::Line, RefKind::Circle, RefKind::Cosine, RefKind::Lemniscate};
  for (RefKind k : ks) {
    check_zero_error<float>(k, Plant::Unicycle, 5.0, kCont, kZoh, "float");
    check_zero_error<float>(k, Plant::Unicycle, 1.0, kCont, kZoh, "float");
  }
}

TEST(ClosedLoopFloat, ZeroErrorBicycleAllReferences) {
  const RefKind ks[] = {RefKind::Line, RefKind::Circle, RefKind::Cosine, RefKind::Lemniscate};
  for (RefKind k : ks) {
    check_zero_error<float>(k, Plant::Bicycle, 5.0, kCont, kZoh, "float");
    check_zero_error<float>(k, Plant::Bicycle, 1.0, kCont, kZoh, "float");
  }
}

TEST(ClosedLoopFloat, PlainEpsTrackingErrorConvergesToEps) {
  const RefKind ks[] = {RefKind::Line, RefKind::Circle, RefKind::Cosine, RefKind::Lemniscate};
  for (RefKind k : ks) check_plain<float>(k, 5.0, 1e-3, "float");
}

TEST(ClosedLoopFloat, BicycleStartingAtRestConverges) {
  const RefKind ks[] = {RefKind::Line, RefKind::Circle, RefKind::Cosine, RefKind::Lemniscate};
  for (RefKind k : ks) check_bicycle_from_rest<float>(k, 5.0, kCont, kZoh, "float");
}
