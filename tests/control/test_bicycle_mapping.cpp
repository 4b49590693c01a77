// Pins the bicycle mapping: eq:bicycle-angular-accel inverts eq:acker_angular_accel,
// matches a finite difference of omega = v tan(phi)/L, and the low-speed mode, limits and
// error paths of map_to_bicycle.
#include <cmath>
#include <limits>

#include "scalar_testing.hpp"
#include "ztrack/control/bicycle_mapping.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using namespace ztrack::control;

TEST_GROUP(BicycleMapping){};

static const BicycleParams<double> kParams{2.5, 0.5, 0.6, 1.0};

static TrackerOutput<double> ok_output(double a, double alpha, double omega_r) {
  TrackerOutput<double> t;
  t.a_m_s2 = a;
  t.alpha_rad_s2 = alpha;
  t.omega_r_rad_s = omega_r;
  t.status = Status::Ok;
  return t;
}

TEST(BicycleMapping, SteeringRateInvertsAngularAcceleration) {
  const double L = 2.5;
  for (int i = 0; i < 10; ++i) {
    const double v = (i % 2 ? -1.0 : 1.0) * (0.6 + 0.8 * i), phi = -0.5 + 0.11 * i;
    const double a = 0.3 * i - 1.2, alpha = 0.2 - 0.05 * i;
    const double xi = bicycle_steering_rate<double>(a, alpha, v, phi, L);
    DOUBLES_EQUAL(alpha, bicycle_angular_accel<double>(a, xi, v, phi, L), 1e-12);
  }
}

// The same inversion in Fixed: xi carries <= 4 ulp (cos, tan <= 2 ulp, the products and the
// quotient by v 0.5 ulp each); mapping it back multiplies that by v / (L cos^2 phi) <= 7.8 / 2.5 *
// 1.4 = 4.4 and adds its own ~4 ulp: <= 22 ulp; tol 64 ulp of Q31.32 (1.5e-8), measured 2.4 ulp.
TEST(BicycleMapping, SteeringRateInvertsAngularAccelerationFixed) {
  using ztrack::Fixed;
  const Fixed L(2.5);
  for (int i = 0; i < 10; ++i) {
    const double vd = (i % 2 ? -1.0 : 1.0) * (0.6 + 0.8 * i), phid = -0.5 + 0.11 * i;
    const double ad = 0.3 * i - 1.2, alphad = 0.2 - 0.05 * i;
    const Fixed xi = bicycle_steering_rate<Fixed>(Fixed(ad), Fixed(alphad), Fixed(vd), Fixed(phid), L);
    DOUBLES_EQUAL(alphad, bicycle_angular_accel<Fixed>(Fixed(ad), xi, Fixed(vd), Fixed(phid), L).to_double(),
                  64.0 * ztrack_test::resolution<Fixed>());
    // And against the double mapping of the same (rounded) inputs.
    DOUBLES_EQUAL(bicycle_steering_rate<double>(ad, alphad, vd, phid, 2.5), xi.to_double(), 1e-6);
  }
  CHECK(m::arith_status<Fixed>() == Status::Ok);
}

TEST(BicycleMapping, AngularAccelerationMatchesFiniteDifferenceOfYawRate) {
  // omega(t) = v(t) tan(phi(t)) / L with v = v0 + a t, phi = phi0 + xi t (eq:acker_angular_accel).
  const double L = 2.5, v0 = 3.0, a = 0.7, phi0 = 0.2, xi = -0.3, h = 1e-5;
  auto omega = [&](double t) { return (v0 + a * t) * std::tan(phi0 + xi * t) / L; };
  const double fd = (omega(h) - omega(-h)) / (2 * h);
  DOUBLES_EQUAL(fd, bicycle_angular_accel<double>(a, xi, v0, phi0, L), 1e-9);
}

TEST(BicycleMapping, MappedAboveThreshold) {
  const VehicleState<double> x = bicycle_vehicle_state<double>(0, 0, 0, 4.0, 0.1, 2.5);
  const BicycleCommand<double> c = map_to_bicycle<double>(ok_output(0.5, 0.05, 0.1), x, kParams);
  CHECK(c.status == Status::Ok);
  CHECK(c.steering_mapped);
  CHECK_FALSE(c.saturated);
  DOUBLES_EQUAL(0.5, c.a_m_s2, 0.0);
  DOUBLES_EQUAL(bicycle_steering_rate<double>(0.5, 0.05, 4.0, 0.1, 2.5), c.xi_rad_s, 1e-15);
}

TEST(BicycleMapping, LowSpeedModeAtRestIsFiniteAndSteersTowardFeedForward) {
  // v = 0: eq:bicycle-angular-accel would divide by zero.
  VehicleState<double> x{};
  const BicycleCommand<double> c = map_to_bicycle<double>(ok_output(1.5, 3.0, 0.2), x, kParams);
  CHECK(c.status == Status::SpeedTooLowForSteering);
  CHECK_FALSE(c.steering_mapped);
  DOUBLES_EQUAL(1.5, c.a_m_s2, 0.0);  // acceleration passes through
  // phi_ff = atan(L omega_r / v_min) = atan(1.0) = 0.785 -> limited to 0.6; rate 4 * 0.6 -> 1.0.
  DOUBLES_EQUAL(1.0, c.xi_rad_s, 1e-15);
  CHECK(c.saturated);
  // Near the feed-forward angle the rate is proportional and unsaturated.
  x.phi_rad = 0.55;
  const BicycleCommand<double> d = map_to_bicycle<double>(ok_output(1.5, 3.0, 0.2), x, kParams);
  DOUBLES_EQUAL(4.0 * (0.6 - 0.55), d.xi_rad_s, 1e-12);
  CHECK_FALSE(d.saturated);
  // Reversing slowly: still the low-speed mode; omega = v tan(phi)/L with v = -v_min, so a
  // negative yaw rate needs a positive steering angle.
  x.v_m_s = -0.3;
  x.phi_rad = 0.0;
  const BicycleCommand<double> e = map_to_bicycle<double>(ok_output(-0.5, 0.0, -0.05), x, kParams);
  CHECK(e.status == Status::SpeedTooLowForSteering);
  DOUBLES_EQUAL(4.0 * std::atan(2.5 * -0.05 / -0.5), e.xi_rad_s, 1e-12);
  CHECK(e.xi_rad_s > 0.0);
  // At rest with a < 0 the vehicle is about to reverse: same reversed sense.
  x.v_m_s = 0.0;
  const BicycleCommand<double> f = map_to_bicycle<double>(ok_output(-0.5, 0.0, -0.05), x, kParams);
  DOUBLES_EQUAL(e.xi_rad_s, f.xi_rad_s, 1e-15);
}

TEST(BicycleMapping, LowSpeedFeedForwardIncludesTheTrackersTurn) {
  // omega_ref = omega_r + alpha / gain: with omega_r = 0 and alpha = 0.1 rad/s^2 the target
  // is atan(2.5 * 0.025 / 0.5) = 0.1244 rad (inside the 0.6 rad limit, rate unsaturated).
  const VehicleState<double> x = bicycle_vehicle_state<double>(0, 0, 0, 0.2, 0.0, 2.5);
  const BicycleCommand<double> c = map_to_bicycle<double>(ok_output(0.3, 0.1, 0.0), x, kParams);
  CHECK(c.status == Status::SpeedTooLowForSteering);
  DOUBLES_EQUAL(4.0 * std::atan(2.5 * (0.1 / 4.0) / 0.5), c.xi_rad_s, 1e-12);
  CHECK_FALSE(c.saturated);
  // alpha = 0 reduces to the reference feed-forward atan(L omega_r / max(v, v_min)).
  const BicycleCommand<double> d = map_to_bicycle<double>(ok_output(0.3, 0.0, 0.04), x, kParams);
  DOUBLES_EQUAL(4.0 * std::atan(2.5 * 0.04 / 0.5), d.xi_rad_s, 1e-12);
}

TEST(BicycleMapping, SteeringLimits) {
  VehicleState<double> x = bicycle_vehicle_state<double>(0, 0, 0, 2.0, 0.6, 2.5);
  // A large positive rate at the steering limit is cut to zero.
  BicycleCommand<double> c = map_to_bicycle<double>(ok_output(0.0, 5.0, 0.0), x, kParams);
  DOUBLES_EQUAL(0.0, c.xi_rad_s, 0.0);
  CHECK(c.saturated);
  // A negative rate at the positive limit is allowed but rate-limited.
  c = map_to_bicycle<double>(ok_output(0.0, -5.0, 0.0), x, kParams);
  DOUBLES_EQUAL(-1.0, c.xi_rad_s, 0.0);
  CHECK(c.saturated);
}

TEST(BicycleMapping, ErrorsGiveZeroCommand) {
  const VehicleState<double> x = bicycle_vehicle_state<double>(0, 0, 0, 3.0, 0.0, 2.5);
  TrackerOutput<double> t = ok_output(1.0, 1.0, 0.0);
  t.status = Status::ReferenceSpeedTooLow;
  BicycleCommand<double> c = map_to_bicycle<double>(t, x, kParams);
  CHECK(c.status == Status::ReferenceSpeedTooLow);
  DOUBLES_EQUAL(0.0, std::fabs(c.a_m_s2) + std::fabs(c.xi_rad_s), 0.0);
  BicycleParams<double> bad = kParams;
  bad.wheelbase_m = 0.0;
  c = map_to_bicycle<double>(ok_output(1.0, 1.0, 0.0), x, bad);
  CHECK(c.status == Status::InvalidArgument);
  bad = kParams;
  bad.max_steer_rad = 1.6;  // beyond pi/2
  CHECK(validate<double>(bad) == Status::InvalidArgument);
  bad = kParams;
  bad.v_min_steer_m_s = 0.0;
  CHECK(validate<double>(bad) == Status::InvalidArgument);
  VehicleState<double> nan_state = x;
  nan_state.phi_rad = std::numeric_limits<double>::quiet_NaN();
  c = map_to_bicycle<double>(ok_output(1.0, 1.0, 0.0), nan_state, kParams);
  CHECK(c.status == Status::NotFinite);
  DOUBLES_EQUAL(0.0, std::fabs(c.a_m_s2) + std::fabs(c.xi_rad_s), 0.0);
  // Float instantiation of the low-speed path.
  const BicycleParams<float> pf{2.5f, 0.5f, 0.6f, 1.0f};
  TrackerOutput<float> tf;
  tf.status = Status::Ok;
  const BicycleCommand<float> cf = map_to_bicycle<float>(tf, VehicleState<float>{}, pf);
  CHECK(cf.status == Status::SpeedTooLowForSteering);
  DOUBLES_EQUAL(0.0, double(cf.xi_rad_s), 0.0);
  // Fixed instantiation of the low-speed path.
  using ztrack::Fixed;
  const BicycleParams<Fixed> pq{Fixed(2.5), Fixed(0.5), Fixed(0.6), Fixed(1)};
  TrackerOutput<Fixed> tq;
  tq.status = Status::Ok;
  const BicycleCommand<Fixed> cq = map_to_bicycle<Fixed>(tq, VehicleState<Fixed>{}, pq);
  CHECK(cq.status == Status::SpeedTooLowForSteering);
  DOUBLES_EQUAL(0.0, cq.xi_rad_s.to_double(), 0.0);
}
