// Closed-loop tracking with Scalar = double on the four analytic references, unicycle and
// bicycle plants, from 5 m off and 60..80 degrees of heading error (figures printed as
// "[fig]" lines; docs/controller.md quotes them).
//   zero-error (thm:eps-path-tracking): < 1e-6 m continuous, < 1e-3 m at 100 Hz ZOH
//   plain eps-tracking (lem:converge_unicycle): | |x - x_r| - eps | < 1e-3 m
#include "closed_loop_checks.hpp"

using namespace cl;

TEST_GROUP(ClosedLoopDouble){};

static const double kCont = 1e-6, kZoh = 1e-3;

TEST(ClosedLoopDouble, ZeroErrorUnicycleLine) {
  check_zero_error<double>(RefKind::Line, Plant::Unicycle, 5.0, kCont, kZoh, "double");
  check_zero_error<double>(RefKind::Line, Plant::Unicycle, 1.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, ZeroErrorUnicycleCircle) {
  check_zero_error<double>(RefKind::Circle, Plant::Unicycle, 5.0, kCont, kZoh, "double");
  check_zero_error<double>(RefKind::Circle, Plant::Unicycle, 1.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, ZeroErrorUnicycleCosine) {
  check_zero_error<double>(RefKind::Cosine, Plant::Unicycle, 5.0, kCont, kZoh, "double");
  check_zero_error<double>(RefKind::Cosine, Plant::Unicycle, 1.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, ZeroErrorUnicycleLemniscate) {
  check_zero_error<double>(RefKind::Lemniscate, Plant::Unicycle, 5.0, kCont, kZoh, "double");
  check_zero_error<double>(RefKind::Lemniscate, Plant::Unicycle, 1.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, ZeroErrorBicycleLine) {
  check_zero_error<double>(RefKind::Line, Plant::Bicycle, 5.0, kCont, kZoh, "double");
  check_zero_error<double>(RefKind::Line, Plant::Bicycle, 1.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, ZeroErrorBicycleCircle) {
  check_zero_error<double>(RefKind::Circle, Plant::Bicycle, 5.0, kCont, kZoh, "double");
  check_zero_error<double>(RefKind::Circle, Plant::Bicycle, 1.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, ZeroErrorBicycleCosine) {
  check_zero_error<double>(RefKind::Cosine, Plant::Bicycle, 5.0, kCont, kZoh, "double");
  check_zero_error<double>(RefKind::Cosine, Plant::Bicycle, 1.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, ZeroErrorBicycleLemniscate) {
  check_zero_error<double>(RefKind::Lemniscate, Plant::Bicycle, 5.0, kCont, kZoh, "double");
  check_zero_error<double>(RefKind::Lemniscate, Plant::Bicycle, 1.0, kCont, kZoh, "double");
}

TEST(ClosedLoopDouble, PlainEpsTrackingErrorConvergesToEps) {
  const RefKind ks[] = {RefKind::Line, RefKind::Circle, RefKind::Cosine, RefKind::Lemniscate};
  for (RefKind k : ks) {
    check_plain<double>(k, 5.0, 1e-3, "double");
    check_plain<double>(k, 1.0, 1e-3, "double");
  }
}

TEST(ClosedLoopDouble, BicycleStartingAtRestConvergesLine) {
  check_bicycle_from_rest<double>(RefKind::Line, 5.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, BicycleStartingAtRestConvergesCircle) {
  check_bicycle_from_rest<double>(RefKind::Circle, 5.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, BicycleStartingAtRestConvergesCosine) {
  check_bicycle_from_rest<double>(RefKind::Cosine, 5.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, BicycleStartingAtRestConvergesLemniscate) {
  check_bicycle_from_rest<double>(RefKind::Lemniscate, 5.0, kCont, kZoh, "double");
}

TEST(ClosedLoopDouble, BicycleFromRestBothTurnDirectionsLine) {
  check_bicycle_from_rest_both_turns<double>(RefKind::Line, 5.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, BicycleFromRestBothTurnDirectionsCircle) {
  check_bicycle_from_rest_both_turns<double>(RefKind::Circle, 5.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, BicycleFromRestBothTurnDirectionsCosine) {
  check_bicycle_from_rest_both_turns<double>(RefKind::Cosine, 5.0, kCont, kZoh, "double");
}
TEST(ClosedLoopDouble, BicycleFromRestBothTurnDirectionsLemniscate) {
  check_bicycle_from_rest_both_turns<double>(RefKind::Lemniscate, 5.0, kCont, kZoh, "double");
}

TEST(ClosedLoopDouble, ZohErrorIsFirstOrderInControlPeriod) {
  // Cosine reference: the held command lags by dt/2, so the residual error scales ~ dt.
  Scenario s100 = scenario(Plant::Unicycle, false);
  Scenario s1k = s100;
  s1k.dt_ctrl_s = 1e-3;
  s1k.substeps = 1;
  const Figures f100 = run_case<double, ctl::ZeroErrorTracker>(RefKind::Cosine, s100, 5.0, kKp, kKd);
  const Figures f1k = run_case<double, ctl::ZeroErrorTracker>(RefKind::Cosine, s1k, 5.0, kKp, kKd);
  print("zero-error cosine unicycle eps=5 double 100Hz-ZOH", f100);
  print("zero-error cosine unicycle eps=5 double 1kHz-ZOH", f1k);
  const double ratio = f100.err_tail_max_m / f1k.err_tail_max_m;
  std::printf("\n  [fig] ZOH tail-error ratio 100 Hz / 1 kHz = %.2f", ratio);
  DOUBLES_EQUAL(10.0, ratio, 2.0);
}
