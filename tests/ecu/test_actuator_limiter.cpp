// Pins the command limiter: saturation, steering slew and jerk limits, NaN handling.
#include "CppUTest/TestHarness.h"

#include <cmath>
#include <limits>

#include "scalar_testing.hpp"
#include "ztrack/ecu/actuator_limiter.hpp"

using namespace ztrack::ecu;

TEST_GROUP(ActuatorLimiter){};

template <class S>
static void limits_hold(double tol) {
  ActuatorLimiter<S> lim;
  ActuatorLimits<S> l;  // 0.6 rad, 1 rad/s, [-6, 2] m/s^2, 10 m/s^3
  CHECK_TRUE(validate(l));
  lim.configure(l);
  lim.reset(S(0), S(0));
  const S dt = S(0.01);
  // Step request of 0.5 rad: slews at 1 rad/s -> 0.01 rad per 10 ms.
  LimitedCommand<S> o = lim.apply(S(0.5), S(5), S(3), dt);
  DOUBLES_EQUAL(0.01, ztrack_test::to_double(o.steer_rad), tol);
  DOUBLES_EQUAL(1.0, ztrack_test::to_double(o.steer_rate_rad_s), tol);  // rate saturated
  DOUBLES_EQUAL(0.1, ztrack_test::to_double(o.accel_m_s2), tol);        // jerk 10 m/s^3 * 10 ms
  CHECK_TRUE(o.limited);
  for (int i = 0; i < 200; ++i) o = lim.apply(S(0.9), S(0), S(3), dt);
  DOUBLES_EQUAL(0.6, ztrack_test::to_double(o.steer_rad), tol);  // angle saturated
  DOUBLES_EQUAL(2.0, ztrack_test::to_double(o.accel_m_s2), tol);  // accel saturated
  for (int i = 0; i < 200; ++i) o = lim.apply(S(-0.9), S(-9), S(-9), dt);
  DOUBLES_EQUAL(-0.6, ztrack_test::to_double(o.steer_rad), tol);
  DOUBLES_EQUAL(-1.0, ztrack_test::to_double(o.steer_rate_rad_s), tol);
  DOUBLES_EQUAL(-6.0, ztrack_test::to_double(o.accel_m_s2), tol);
  // NaN: the held values are kept, rate zero, flagged.
  const S nan = ztrack_test::not_finite<S>();  // +inf for Fixed (its only non-finite values)
  o = lim.apply(nan, nan, nan, dt);
  CHECK_TRUE(o.not_finite);
  DOUBLES_EQUAL(-0.6, ztrack_test::to_double(o.steer_rad), tol);
  DOUBLES_EQUAL(0.0, ztrack_test::to_double(o.steer_rate_rad_s), 0.0);
  DOUBLES_EQUAL(-6.0, ztrack_test::to_double(o.accel_m_s2), tol);
  // A NaN period freezes the output instead of jumping.
  o = lim.apply(S(0.6), S(0), S(2), nan);
  DOUBLES_EQUAL(-0.6, ztrack_test::to_double(o.steer_rad), tol);
}

TEST(ActuatorLimiter, SaturationSlewJerkNanDouble) { limits_hold<double>(1e-12); }
TEST(ActuatorLimiter, SaturationSlewJerkNanFloat) { limits_hold<float>(1e-5); }
// Fixed: each output is a sum of at most 200 exact sums of rounded steps (dt = 0.01 is 0.5 ulp
// off, rate * dt one rounding), so 200 x 1 ulp = 4.7e-8 bounds the drift; the limits are exact.
TEST(ActuatorLimiter, SaturationSlewJerkNanFixed) {
  limits_hold<ztrack::Fixed>(200 * ztrack_test::resolution<ztrack::Fixed>());
  ztrack::m::clear_arith_status<ztrack::Fixed>();
}

TEST(ActuatorLimiter, LimitsOutsideTheDbcRangeAreInvalid) {
  ActuatorLimits<double> l;
  l.max_steer_rad = 1.2;  // STEER_ANGLE_CMD is [-1, 1] rad
  CHECK_FALSE(validate(l));
  l = ActuatorLimits<double>{};
  l.min_accel_m_s2 = -12.0;  // ACCEL_REQ is [-10, 5]
  CHECK_FALSE(validate(l));
  l = ActuatorLimits<double>{};
  l.max_jerk_m_s3 = std::nan("");
  CHECK_FALSE(validate(l));
}

// Mutation survivors (docs/mutation-testing.md): the open bound of max_accel_m_s2 and the
// unlimited command's flags.
TEST(ActuatorLimiter, ZeroMaxAccelIsInvalidAndAnUnlimitedCommandIsNotFlagged) {
  ActuatorLimits<double> l;
  l.max_accel_m_s2 = 0.0;  // (0, 5]
  CHECK_FALSE(validate(l));
  l.max_accel_m_s2 = 5.0;
  CHECK_TRUE(validate(l));
  const LimitedCommand<double> none;
  CHECK_FALSE(none.limited);
  CHECK_FALSE(none.not_finite);
  CHECK_EQUAL(1, none.gear);
  ActuatorLimiter<double> lim;
  lim.configure(ActuatorLimits<double>{});
  lim.reset(0.0, 0.0);
  const LimitedCommand<double> c = lim.apply(0.001, 0.1, 0.05, 0.01);  // inside every limit
  CHECK_FALSE(c.limited);
  CHECK_FALSE(c.not_finite);
  DOUBLES_EQUAL(0.001, c.steer_rad, 1e-15);
  DOUBLES_EQUAL(0.05, c.accel_m_s2, 1e-15);
}
