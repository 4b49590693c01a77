// loop::BicyclePlant in float, double and Fixed: configuration checks, the exact circle, the
// float plant within float rounding of the double one, NotFinite from advance(), and the gear.
#include <cmath>
#include <limits>

#include "ztrack/loop/bicycle_plant.hpp"

#include "scalar_testing.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;

TEST_GROUP(BicyclePlant){};

TEST(BicyclePlant, RejectsBadParametersAndKeepsThePrevious) {
  loop::BicyclePlant<float> pl;
  loop::BicyclePlantParams<float> p;
  p.substeps = 4;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(p)));
  loop::BicyclePlantParams<float> bad = p;
  bad.substeps = 0;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pl.configure(bad)));
  bad = p;
  bad.max_steer_rad = 1.6f;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pl.configure(bad)));
  bad = p;
  bad.tau_accel_s = std::numeric_limits<float>::infinity();
  CHECK_EQUAL(int(Status::InvalidArgument), int(pl.configure(bad)));
  CHECK_EQUAL(4, pl.params().substeps);
}

// Half a turn on the circle of radius R = 10 m at 5 m/s (6280 RK4 sub-steps): double
// within 1e-9 m of the exact circle; float measured 6.3e-4 m off (the heading, ~3 rad,
// gains 5e-4 rad per sub-step with an ulp of 2.4e-7 rad: up to ~1.5e-3 rad, x R = 10 m,
// if every rounding went one way), bound 5e-3 m.
template <class S>
static void circle(double tol) {
  loop::BicyclePlant<S> pl;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(loop::BicyclePlantParams<S>{})));
  const double R = 10, v = 5;
  loop::BicyclePlantState<S> x0{};
  x0.v_m_s = S(v);
  x0.steer_rad = S(std::atan(2.5 / R));
  pl.reset(x0);
  const int n = 628;
  for (int i = 0; i < n; ++i) {
    CHECK_EQUAL(int(Status::Ok), int(pl.advance(app::ActuatorCommand<S>{x0.steer_rad, S(0), S(0)}, S(0.01))));
  }
  const double th = v / R * n * 0.01;
  DOUBLES_EQUAL(R * std::sin(th), ztrack_test::to_double(pl.state().x_m), tol);
  DOUBLES_EQUAL(R * (1 - std::cos(th)), ztrack_test::to_double(pl.state().y_m), tol);
}
TEST(BicyclePlant, CircleDouble) { circle<double>(1e-9); }
TEST(BicyclePlant, CircleFloat) { circle<float>(5e-3); }
// Fixed: absolute rounding, 2^-32 per operation. Each of the 6280 RK4 sub-steps rounds the
// heading increment (four stages of v tan(phi) / L h, <= 2 ulp each) by <= 8 ulp, so the heading
// drifts by <= 6280 * 8 ulp = 1.2e-5 rad, i.e. 1.2e-4 m at R = 10 m, plus the positions' own
// <= 8 ulp per sub-step (1.2e-5 m): bound 2e-4 m (float's is 5e-3; measured 5.1e-6 m: the
// roundings do not all go one way).
TEST(BicyclePlant, CircleFixed) {
  circle<ztrack::Fixed>(2e-4);
  CHECK(m::arith_status<ztrack::Fixed>() == Status::Ok);
}

TEST(BicyclePlant, NonFiniteStateIsReported) {
  loop::BicyclePlant<double> pl;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(loop::BicyclePlantParams<double>{})));
  loop::BicyclePlantState<double> x0{};
  x0.x_m = std::numeric_limits<double>::quiet_NaN();
  x0.v_m_s = 1.0;
  pl.reset(x0);
  CHECK_EQUAL(int(Status::NotFinite), int(pl.advance(app::ActuatorCommand<double>{0, 0, 0}, 0.01)));
  // A non-finite command is not a non-finite state: it is the safe command.
  x0.x_m = 0.0;
  pl.reset(x0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(int(Status::Ok), int(pl.advance(app::ActuatorCommand<double>{nan, nan, nan}, 0.01)));
}

// Gear input (ActuatorCommand::gear): engaged only at standstill; gear -1 keeps v <= 0, a > 0
// brakes a reversing vehicle to a stop and it does not roll forward; gear +1 as before.
TEST(BicyclePlant, ReverseGearEngagedAtStandstillOnly) {
  loop::BicyclePlant<double> pl;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(loop::BicyclePlantParams<double>{})));
  loop::BicyclePlantState<double> x0{};
  x0.v_m_s = 1.0;
  pl.reset(x0);
  // Moving forward, reverse asked with a < 0: the gear stays +1 while moving (a brakes).
  for (int i = 0; i < 10; ++i) pl.advance(app::ActuatorCommand<double>{0, 0, -2.0, -1}, 0.01);
  LONGS_EQUAL(1, int(pl.state().gear));
  DOUBLES_EQUAL(0.8, pl.state().v_m_s, 1e-12);
  // Braking in forward gear stops it at 0, and it does not roll backwards.
  for (int i = 0; i < 100; ++i) pl.advance(app::ActuatorCommand<double>{0, 0, -2.0, 1}, 0.01);
  LONGS_EQUAL(1, int(pl.state().gear));
  DOUBLES_EQUAL(0.0, pl.state().v_m_s, 0.0);
  const double x_stop = pl.state().x_m;
  // At standstill reverse is engaged: a < 0 now drives backwards, x decreases.
  for (int i = 0; i < 100; ++i) pl.advance(app::ActuatorCommand<double>{0, 0, -1.0, -1}, 0.01);
  LONGS_EQUAL(-1, int(pl.state().gear));
  DOUBLES_EQUAL(-1.0, pl.state().v_m_s, 1e-12);
  CHECK_TRUE(pl.state().x_m < x_stop - 0.49);
  // Forward asked while reversing: the gear stays -1 (a > 0 brakes) until v == 0.
  pl.advance(app::ActuatorCommand<double>{0, 0, 2.0, 1}, 0.01);
  LONGS_EQUAL(-1, int(pl.state().gear));
  CHECK_TRUE(pl.state().v_m_s < 0.0);
  // Braking in reverse gear stops it and it does not roll forward.
  for (int i = 0; i < 100; ++i) pl.advance(app::ActuatorCommand<double>{0, 0, 2.0, -1}, 0.01);
  DOUBLES_EQUAL(0.0, pl.state().v_m_s, 0.0);
  LONGS_EQUAL(-1, int(pl.state().gear));
  // At standstill forward is engaged again.
  pl.advance(app::ActuatorCommand<double>{0, 0, 1.0, 1}, 0.01);
  LONGS_EQUAL(1, int(pl.state().gear));
  CHECK_TRUE(pl.state().v_m_s > 0.0);
  // Reset clips the speed to the gear's side; a gear other than -1 is +1.
  x0.v_m_s = -2.0;
  x0.gear = -1;
  pl.reset(x0);
  DOUBLES_EQUAL(-2.0, pl.state().v_m_s, 0.0);
  x0.gear = 3;
  pl.reset(x0);
  LONGS_EQUAL(1, int(pl.state().gear));
  DOUBLES_EQUAL(0.0, pl.state().v_m_s, 0.0);
  // A non-finite command in reverse brakes toward standstill (a = +max_accel).
  x0.gear = -1;
  x0.v_m_s = -1.0;
  pl.reset(x0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 100; ++i) pl.advance(app::ActuatorCommand<double>{nan, nan, nan, -1}, 0.01);
  DOUBLES_EQUAL(0.0, pl.state().v_m_s, 0.0);
}

// Dead time and lag (docs/actuator-dynamics.md). A dead time of 50 ms on the acceleration:
// the speed stays put for 50 ms after the command, then rises at the commanded rate (the
// sub-step splits at the switch, so the ramp is exact to rounding).
TEST(BicyclePlant, AccelerationDeadTimeShiftsTheCommandExactly) {
  loop::BicyclePlant<double, 64> pl;
  loop::BicyclePlantParams<double> p;
  p.delay_accel_s = 0.045;  // a multiple of the 1 ms sub-step (split inside a sub-step: test_bicycle_plant_edges.cpp)
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(p)));
  loop::BicyclePlantState<double> x0{};
  x0.v_m_s = 2.0;
  pl.reset(x0);
  for (int k = 0; k < 4; ++k) CHECK_EQUAL(int(Status::Ok), int(pl.advance(app::ActuatorCommand<double>{0, 0, 1.0}, 0.01)));
  DOUBLES_EQUAL(2.0, pl.state().v_m_s, 1e-15);  // t = 0.04 < 0.045
  for (int k = 0; k < 6; ++k) CHECK_EQUAL(int(Status::Ok), int(pl.advance(app::ActuatorCommand<double>{0, 0, 1.0}, 0.01)));
  DOUBLES_EQUAL(2.0 + (0.1 - 0.045), pl.state().v_m_s, 1e-12);
  DOUBLES_EQUAL(1.0, pl.state().accel_m_s2, 0.0);
}

// The steering servo: the setpoint integrates the commanded rate, the angle follows it with
// the lag tau: for a rate step xi from rest, phi(t) = xi (t - tau (1 - e^(-t/tau))), and
// the actual rate xi (1 - e^(-t/tau)); with a dead time d the same curve starts d later.
TEST(BicyclePlant, SteeringServoLagAndDeadTime) {
  for (double d : {0.0, 0.1}) {
    loop::BicyclePlant<double, 64> pl;
    loop::BicyclePlantParams<double> p;
    p.tau_steer_s = 0.2;
    p.delay_steer_s = d;
    CHECK_EQUAL(int(Status::Ok), int(pl.configure(p)));
    loop::BicyclePlantState<double> x0{};
    x0.v_m_s = 1.0;
    pl.reset(x0);
    const double xi = 0.4, tau = 0.2;
    for (int k = 0; k < 100; ++k) pl.advance(app::ActuatorCommand<double>{0, xi, 0}, 0.01);
    const double t = 1.0 - d;
    DOUBLES_EQUAL(xi * (t - tau * (1 - std::exp(-t / tau))), pl.state().steer_rad, 1e-9);
    DOUBLES_EQUAL(xi * (1 - std::exp(-t / tau)), pl.state().steer_rate_rad_s, 1e-9);
  }
}

// The actual steering rate is limited, not the commanded one: a large setpoint rate for one
// period moves the angle at most max_steer_rate afterwards.
TEST(BicyclePlant, ServoRateLimitIsOnTheAngle) {
  loop::BicyclePlant<double> pl;
  loop::BicyclePlantParams<double> p;
  p.tau_steer_s = 0.1;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(p)));
  pl.reset(loop::BicyclePlantState<double>{});
  pl.advance(app::ActuatorCommand<double>{0, 30.0, 0}, 0.01);  // setpoint to 0.3 rad
  for (int k = 0; k < 5; ++k) {
    const double before = pl.state().steer_rad;
    pl.advance(app::ActuatorCommand<double>{0, 0, 0}, 0.01);
    CHECK(pl.state().steer_rad - before <= 2.0 * 0.01 + 1e-12);
  }
  DOUBLES_EQUAL(0.3, pl.steer_setpoint_rad(), 1e-12);
}

// Dead times need a delay line: a plant without one refuses them; a full line is a
// Status (nothing advanced), never an overwrite.
TEST(BicyclePlant, DelayLineCapacityIsAStatus) {
  loop::BicyclePlantParams<double> p;
  p.delay_steer_s = 0.5;
  loop::BicyclePlant<double> none;
  CHECK_EQUAL(int(Status::CapacityExceeded), int(none.configure(p)));
  loop::BicyclePlant<double, 4> small;
  CHECK_EQUAL(int(Status::Ok), int(small.configure(p)));
  small.reset(loop::BicyclePlantState<double>{});
  Status st = Status::Ok;
  int k = 0;
  for (; k < 10 && st == Status::Ok; ++k) {
    st = small.advance(app::ActuatorCommand<double>{0, 0.01 * (k % 2), 0}, 0.01);
  }
  CHECK_EQUAL(int(Status::CapacityExceeded), int(st));
  LONGS_EQUAL(5, k);  // four commands fit within the 0.5 s the line must remember
  LONGS_EQUAL(4, small.delay_line_size());
  // A repeated command takes no entry.
  loop::BicyclePlant<double, 4> same;
  CHECK_EQUAL(int(Status::Ok), int(same.configure(p)));
  same.reset(loop::BicyclePlantState<double>{});
  for (int i = 0; i < 100; ++i) CHECK_EQUAL(int(Status::Ok), int(same.advance(app::ActuatorCommand<double>{0, 0.1, 0}, 0.01)));
  LONGS_EQUAL(1, same.delay_line_size());
  // Out of range: a dead time or lag beyond 1 s.
  p.delay_steer_s = 1.5;
  CHECK_EQUAL(int(Status::InvalidArgument), int(small.configure(p)));
}
