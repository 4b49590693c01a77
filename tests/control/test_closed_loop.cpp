// Closed-loop tracking with Scalar = double on the four analytic references, unicycle and
// bicycle plants, from 5 m off and 60..80 degrees of heading error (figures printed as
// "[fig]" lines; docs/controller.md quotes them).
//   zero-error (thm:eps-path-tracking): < 1e-6 m continuous, < 1e-3 m at 100 Hz ZOH
//   plain eps-tracking (lem:converge_unicycle): | |x - x_r| - eps | < 1e-3 m
#include "closed_loop_checks.hpp"

using namespace cl;

TEST_GROUP(ClosedLoopDouble){};

static const Suite kDouble{1e-6, 1e-3, "double"};  // tol_cont_m, tol_zoh_m

// ZeroError{Unicycle,Bicycle}{Line,Circle,Cosine,Lemniscate}: eps = 5 m and 1 m.
ZT_CL_ZERO_ERROR_TESTS(ClosedLoopDouble, double, kDouble, Unicycle)
ZT_CL_ZERO_ERROR_TESTS(ClosedLoopDouble, double, kDouble, Bicycle)

TEST(ClosedLoopDouble, PlainEpsTrackingErrorConvergesToEps) {
  const double eps_m[] = {5.0, 1.0};
  check_plain_all_references<double>(kDouble, eps_m, 1e-3);
}

// BicycleStartingAtRestConverges{Line,Circle,Cosine,Lemniscate}.
ZT_CL_FROM_REST_TESTS(ClosedLoopDouble, double, kDouble)

// BicycleFromRestBothTurnDirections{Line,Circle,Cosine,Lemniscate}.
ZT_CL_BOTH_TURNS_TEST(ClosedLoopDouble, double, kDouble, Line)
ZT_CL_BOTH_TURNS_TEST(ClosedLoopDouble, double, kDouble, Circle)
ZT_CL_BOTH_TURNS_TEST(ClosedLoopDouble, double, kDouble, Cosine)
ZT_CL_BOTH_TURNS_TEST(ClosedLoopDouble, double, kDouble, Lemniscate)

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
