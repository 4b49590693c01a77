// Edge cases of loop/bicycle_plant.hpp in double, float and Fixed (and the delay-line
// capacities the suite uses): every parameter check of configure(), the capacity refusal,
// reset()'s clipping, gear interlock and non-finite commands per Scalar, the steering end stops
// and the servo's setpoint limit, the acceleration lag (forward and reverse), dead times on
// one or both channels, and which state component advance() reports as NotFinite.
#include <cmath>
#include <cstddef>
#include <limits>

#include "ztrack/loop/bicycle_plant.hpp"

#include "scalar_testing.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using ztrack_test::to_double;

namespace {

template <class S>
S sc(double v) {
  return S(v);
}

template <class S>
app::ActuatorCommand<S> cmd(double xi, double a, int gear = 1) {
  app::ActuatorCommand<S> c{};
  c.steer_rate_rad_s = sc<S>(xi);
  c.accel_m_s2 = sc<S>(a);
  c.gear = static_cast<std::int8_t>(gear);
  return c;
}

/// Per-Scalar tolerance of a value of order 1 after up to ~100 advances (1000 RK4 sub-steps):
/// double 1e-12, float 1e-5; Fixed 1e-6 (2^-32 = 2.3e-10 per rounding, a few thousand roundings:
/// the acceleration lag measured 1.8e-7).
template <class S>
double tol() {
  return std::is_same<S, double>::value ? 1e-12 : (std::is_same<S, float>::value ? 1e-5 : 1e-6);
}

template <class S, std::size_t Cap>
void advance_n(loop::BicyclePlant<S, Cap>& pl, const app::ActuatorCommand<S>& c, int n) {
  for (int i = 0; i < n; ++i) CHECK_EQUAL(int(Status::Ok), int(pl.advance(c, sc<S>(0.01))));
}

/// configure() refuses each out-of-range parameter (InvalidArgument) and keeps the previous
/// parameters (marked by substeps = 7); the inclusive bounds are accepted; a valid dead time is
/// CapacityExceeded on a plant with fewer than 2 delay-line entries, else accepted.
template <class S, std::size_t Cap>
void check_parameter_table(S non_finite) {
  using P = loop::BicyclePlantParams<S>;
  loop::BicyclePlant<S, Cap> pl;
  P good;
  good.substeps = 7;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(good)));
  struct Case {
    void (*mutate)(P&, S);
  };
  const Case bad[] = {
      {[](P& p, S) { p.wheelbase_m = S(0); }},
      {[](P& p, S) { p.wheelbase_m = sc<S>(-1); }},
      {[](P& p, S) { p.max_steer_rad = S(0); }},
      {[](P& p, S) { p.max_steer_rad = c<S>(1.57); }},
      {[](P& p, S) { p.max_steer_rate_rad_s = S(0); }},
      {[](P& p, S) { p.max_accel_m_s2 = sc<S>(-4); }},
      {[](P& p, S) { p.tau_steer_s = sc<S>(-0.01); }},
      {[](P& p, S) { p.tau_accel_s = sc<S>(-0.01); }},
      {[](P& p, S) { p.tau_steer_s = sc<S>(1.01); }},
      {[](P& p, S) { p.tau_accel_s = sc<S>(1.01); }},
      {[](P& p, S) { p.delay_steer_s = sc<S>(-0.01); }},
      {[](P& p, S) { p.delay_accel_s = sc<S>(-0.01); }},
      {[](P& p, S) { p.delay_steer_s = sc<S>(1.01); }},
      {[](P& p, S) { p.delay_accel_s = sc<S>(1.01); }},
      {[](P& p, S) { p.substeps = 0; }},
      {[](P& p, S) { p.substeps = 1001; }},
      // Non-finite values that pass every comparison: only the finiteness check refuses them.
      {[](P& p, S nf) { p.wheelbase_m = nf; }},
      {[](P& p, S nf) { p.max_steer_rate_rad_s = nf; }},
      {[](P& p, S nf) { p.max_accel_m_s2 = nf; }},
  };
  int k = 0;
  for (const Case& cs : bad) {
    P p = good;
    p.substeps = 5;
    cs.mutate(p, non_finite);
    if (int(Status::InvalidArgument) != int(pl.configure(p))) FAIL(("accepted bad case " + std::to_string(k)).c_str());
    LONGS_EQUAL(7, pl.params().substeps);
    ++k;
  }
  // The inclusive bounds: lags of 0 and 1 s, substeps 1 and 1000, max_steer just below 1.57.
  P edge = good;
  edge.tau_steer_s = S(1);
  edge.tau_accel_s = S(1);
  edge.substeps = 1000;
  edge.max_steer_rad = sc<S>(1.5699);
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(edge)));
  LONGS_EQUAL(1000, pl.params().substeps);
  edge.substeps = 1;
  edge.tau_steer_s = S(0);
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(edge)));
  LONGS_EQUAL(1, pl.params().substeps);
  // A valid dead time on either channel: refused without a delay line of >= 2 entries.
  const int expect = Cap < 2 ? int(Status::CapacityExceeded) : int(Status::Ok);
  P d = good;
  d.delay_steer_s = sc<S>(0.02);
  CHECK_EQUAL(expect, int(pl.configure(d)));
  d = good;
  d.delay_accel_s = sc<S>(0.02);
  CHECK_EQUAL(expect, int(pl.configure(d)));
  LONGS_EQUAL(Cap < 2 ? 1 : 7, pl.params().substeps);
}

}  // namespace

TEST_GROUP(BicyclePlantEdges){};

// Each parameter check of configure() refuses its bad value and keeps the previous parameters (double).
TEST(BicyclePlantEdges, ParameterTableDouble) {
  check_parameter_table<double, 0>(std::numeric_limits<double>::infinity());
  check_parameter_table<double, 1>(std::numeric_limits<double>::infinity());
  check_parameter_table<double, 2>(std::numeric_limits<double>::infinity());
  check_parameter_table<double, 4>(std::numeric_limits<double>::infinity());
  check_parameter_table<double, 64>(std::numeric_limits<double>::infinity());
  check_parameter_table<double, 1024>(std::numeric_limits<double>::infinity());
}
// The same table in float and Fixed (Fixed's non-finite value is its saturation +inf).
TEST(BicyclePlantEdges, ParameterTableFloatAndFixed) {
  check_parameter_table<float, 0>(std::numeric_limits<float>::infinity());
  check_parameter_table<Fixed, 0>(Fixed::inf());
  m::clear_arith_status<Fixed>();
}

// A NaN parameter fails its own comparison (NaN > 0 and NaN >= 0 are false): refused.
TEST(BicyclePlantEdges, NanParametersAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  loop::BicyclePlant<double, 64> pl;
  double loop::BicyclePlantParams<double>::*fields[] = {
      &loop::BicyclePlantParams<double>::wheelbase_m,   &loop::BicyclePlantParams<double>::max_steer_rad,
      &loop::BicyclePlantParams<double>::max_steer_rate_rad_s, &loop::BicyclePlantParams<double>::max_accel_m_s2,
      &loop::BicyclePlantParams<double>::tau_steer_s,   &loop::BicyclePlantParams<double>::tau_accel_s,
      &loop::BicyclePlantParams<double>::delay_steer_s, &loop::BicyclePlantParams<double>::delay_accel_s};
  for (auto f : fields) {
    loop::BicyclePlantParams<double> p;
    p.*f = nan;
    CHECK_EQUAL(int(Status::InvalidArgument), int(pl.configure(p)));
  }
}

// A dead time on either channel needs a delay line of >= 2 entries: capacity 0 and 1 refuse it
// (CapacityExceeded, previous parameters kept); 2 accepts it; no dead time needs no line.
TEST(BicyclePlantEdges, DeadTimeNeedsTwoEntries) {
  loop::BicyclePlantParams<double> p;
  p.substeps = 3;
  loop::BicyclePlant<double> none;
  CHECK_EQUAL(int(Status::Ok), int(none.configure(p)));
  p.substeps = 4;
  p.delay_accel_s = 0.02;  // the accel channel alone
  CHECK_EQUAL(int(Status::CapacityExceeded), int(none.configure(p)));
  LONGS_EQUAL(3, none.params().substeps);
  loop::BicyclePlant<double, 1> one;
  CHECK_EQUAL(int(Status::CapacityExceeded), int(one.configure(p)));
  p.delay_accel_s = 0;
  p.delay_steer_s = 0.02;
  CHECK_EQUAL(int(Status::CapacityExceeded), int(one.configure(p)));
  p.delay_steer_s = 0;
  CHECK_EQUAL(int(Status::Ok), int(one.configure(p)));
  loop::BicyclePlant<double, 2> two;
  p.delay_accel_s = 1.0;  // the inclusive bound
  p.delay_steer_s = 1.0;
  CHECK_EQUAL(int(Status::Ok), int(two.configure(p)));
}

namespace {

/// reset(): steering clipped to the stops, speed to the gear's side, the servo setpoint at
/// phi + tau rate within +-(max_steer + tau max_rate); without a lag the setpoint is phi.
template <class S, std::size_t Cap = 0>
void check_reset() {
  loop::BicyclePlant<S, Cap> pl;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(loop::BicyclePlantParams<S>{})));
  loop::BicyclePlantState<S> s{};
  s.gear = -1;
  s.v_m_s = sc<S>(2);  // forward speed in reverse gear: clipped to 0
  s.steer_rad = sc<S>(0.9);
  pl.reset(s);
  LONGS_EQUAL(-1, int(pl.state().gear));
  DOUBLES_EQUAL(0.0, to_double(pl.state().v_m_s), 0.0);
  DOUBLES_EQUAL(0.6, to_double(pl.state().steer_rad), tol<S>());
  DOUBLES_EQUAL(0.6, to_double(pl.steer_setpoint_rad()), tol<S>());  // tau = 0: the angle
  s.steer_rad = sc<S>(-0.9);
  s.v_m_s = sc<S>(-1.5);
  pl.reset(s);
  DOUBLES_EQUAL(-1.5, to_double(pl.state().v_m_s), tol<S>());
  DOUBLES_EQUAL(-0.6, to_double(pl.state().steer_rad), tol<S>());

  loop::BicyclePlantParams<S> p;
  p.tau_steer_s = sc<S>(0.1);  // setpoint limit 0.6 + 0.1 * 2 = 0.8
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(p)));
  s = loop::BicyclePlantState<S>{};
  s.steer_rad = sc<S>(0.5);
  s.steer_rate_rad_s = sc<S>(1);  // setpoint 0.5 + 0.1 = 0.6
  pl.reset(s);
  DOUBLES_EQUAL(0.6, to_double(pl.steer_setpoint_rad()), tol<S>());
  s.steer_rate_rad_s = sc<S>(5);  // 0.5 + 0.5 = 1.0, clipped to 0.8
  pl.reset(s);
  DOUBLES_EQUAL(0.8, to_double(pl.steer_setpoint_rad()), tol<S>());
  s.steer_rad = sc<S>(-0.5);
  s.steer_rate_rad_s = sc<S>(-5);
  pl.reset(s);
  DOUBLES_EQUAL(-0.8, to_double(pl.steer_setpoint_rad()), tol<S>());
}

}  // namespace

// reset() clips steering, speed (gear side) and the servo setpoint, in each Scalar.
TEST(BicyclePlantEdges, ResetClipsDouble) { check_reset<double>(); }
TEST(BicyclePlantEdges, ResetClipsFloat) { check_reset<float>(); }
TEST(BicyclePlantEdges, ResetClipsFixed) {
  check_reset<Fixed>();
  CHECK(m::arith_status<Fixed>() == Status::Ok);
}

namespace {

/// Gear interlock and safe command per Scalar: reverse engaged at standstill, a < 0 drives
/// backwards at exactly a t; a non-finite command in reverse brakes (+max_accel) to standstill and
/// keeps the steering angle; forward engaged again; a non-finite command forward brakes at -4.
template <class S, std::size_t Cap = 0>
void check_gear_and_safe_command(S nf) {
  loop::BicyclePlant<S, Cap> pl;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(loop::BicyclePlantParams<S>{})));
  loop::BicyclePlantState<S> s{};
  s.steer_rad = sc<S>(0.1);
  pl.reset(s);
  advance_n(pl, cmd<S>(0, -1, -1), 20);  // 0.2 s at -1 m/s^2
  LONGS_EQUAL(-1, int(pl.state().gear));
  DOUBLES_EQUAL(-0.2, to_double(pl.state().v_m_s), tol<S>());
  DOUBLES_EQUAL(-1.0, to_double(pl.state().accel_m_s2), tol<S>());
  app::ActuatorCommand<S> bad{};
  bad.steer_rate_rad_s = nf;
  bad.accel_m_s2 = nf;
  bad.gear = 1;  // asked while moving: not engaged
  pl.advance(bad, sc<S>(0.01));
  LONGS_EQUAL(-1, int(pl.state().gear));
  DOUBLES_EQUAL(-0.16, to_double(pl.state().v_m_s), tol<S>());  // braked at +4 m/s^2
  DOUBLES_EQUAL(4.0, to_double(pl.state().accel_m_s2), tol<S>());
  DOUBLES_EQUAL(0.1, to_double(pl.state().steer_rad), tol<S>());  // zero steering rate
  DOUBLES_EQUAL(0.0, to_double(pl.state().steer_rate_rad_s), 0.0);
  bad.gear = -1;
  for (int i = 0; i < 10; ++i) pl.advance(bad, sc<S>(0.01));
  DOUBLES_EQUAL(0.0, to_double(pl.state().v_m_s), 0.0);  // stopped, does not roll forward
  advance_n(pl, cmd<S>(0, 2, 1), 10);                     // standstill: forward engaged
  LONGS_EQUAL(1, int(pl.state().gear));
  DOUBLES_EQUAL(0.2, to_double(pl.state().v_m_s), tol<S>());
  bad.gear = 1;
  pl.advance(bad, sc<S>(0.01));
  DOUBLES_EQUAL(0.16, to_double(pl.state().v_m_s), tol<S>());
  DOUBLES_EQUAL(-4.0, to_double(pl.state().accel_m_s2), tol<S>());
  for (int i = 0; i < 10; ++i) pl.advance(bad, sc<S>(0.01));  // stops after 0.04 s
  DOUBLES_EQUAL(0.0, to_double(pl.state().v_m_s), 0.0);       // and does not roll backwards
  LONGS_EQUAL(1, int(pl.state().gear));
}

}  // namespace

// Gear interlock and the safe command for non-finite inputs, in each Scalar.
TEST(BicyclePlantEdges, GearAndSafeCommandDouble) {
  check_gear_and_safe_command<double>(std::numeric_limits<double>::quiet_NaN());
}
TEST(BicyclePlantEdges, GearAndSafeCommandFloat) {
  check_gear_and_safe_command<float>(std::numeric_limits<float>::infinity());
}
TEST(BicyclePlantEdges, GearAndSafeCommandFixed) {
  check_gear_and_safe_command<Fixed>(Fixed::inf());
  m::clear_arith_status<Fixed>();
}

namespace {

/// Without a lag: the commanded rate is clipped to max_rate (2), the angle stops at +-0.6
/// and leaves the stop at once when the rate reverses.
template <class S, std::size_t Cap = 0>
void check_end_stops_direct() {
  loop::BicyclePlant<S, Cap> pl;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(loop::BicyclePlantParams<S>{})));
  loop::BicyclePlantState<S> s{};
  s.v_m_s = sc<S>(1);
  s.steer_rad = sc<S>(0.5);
  pl.reset(s);
  advance_n(pl, cmd<S>(5, 0), 3);  // 0.03 s at the clipped 2 rad/s: 0.56
  DOUBLES_EQUAL(0.56, to_double(pl.state().steer_rad), tol<S>());
  DOUBLES_EQUAL(2.0, to_double(pl.state().steer_rate_rad_s), 0.0);
  advance_n(pl, cmd<S>(5, 0), 10);  // held at the stop
  DOUBLES_EQUAL(0.6, to_double(pl.state().steer_rad), tol<S>());
  advance_n(pl, cmd<S>(-1, 0), 10);  // off the stop at once: 0.6 - 0.1
  DOUBLES_EQUAL(0.5, to_double(pl.state().steer_rad), tol<S>());
  advance_n(pl, cmd<S>(-2, 0), 60);  // to the other stop and held
  DOUBLES_EQUAL(-0.6, to_double(pl.state().steer_rad), tol<S>());
  advance_n(pl, cmd<S>(1, 0), 10);
  DOUBLES_EQUAL(-0.5, to_double(pl.state().steer_rad), tol<S>());
}

/// With the servo lag tau = 0.1 (setpoint limit 0.6 + 0.1 * 2 = 0.8): a large positive rate
/// drives the setpoint to 0.8 and stops it there, the angle to its stop 0.6; a negative rate
/// then moves the setpoint off its limit at once (0.8 - 0.1) while the angle stays at the stop
/// (it is driven toward +, rate (0.7 - 0.6) / 0.1 = 1); the same mirrored at -0.8.
template <class S, std::size_t Cap = 0>
void check_servo_setpoint_limit() {
  loop::BicyclePlant<S, Cap> pl;
  loop::BicyclePlantParams<S> p;
  p.tau_steer_s = sc<S>(0.1);
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(p)));
  loop::BicyclePlantState<S> s{};
  s.v_m_s = sc<S>(1);
  pl.reset(s);
  advance_n(pl, cmd<S>(10, 0), 60);
  DOUBLES_EQUAL(0.8, to_double(pl.steer_setpoint_rad()), tol<S>());
  DOUBLES_EQUAL(0.6, to_double(pl.state().steer_rad), tol<S>());
  advance_n(pl, cmd<S>(-1, 0), 10);
  DOUBLES_EQUAL(0.7, to_double(pl.steer_setpoint_rad()), tol<S>());
  DOUBLES_EQUAL(0.6, to_double(pl.state().steer_rad), tol<S>());
  DOUBLES_EQUAL(1.0, to_double(pl.state().steer_rate_rad_s), 100 * tol<S>());
  advance_n(pl, cmd<S>(-10, 0), 80);
  DOUBLES_EQUAL(-0.8, to_double(pl.steer_setpoint_rad()), tol<S>());
  DOUBLES_EQUAL(-0.6, to_double(pl.state().steer_rad), tol<S>());
  DOUBLES_EQUAL(-2.0, to_double(pl.state().steer_rate_rad_s), 100 * tol<S>());  // (-0.8 + 0.6) / 0.1
  advance_n(pl, cmd<S>(1, 0), 10);
  DOUBLES_EQUAL(-0.7, to_double(pl.steer_setpoint_rad()), tol<S>());
  DOUBLES_EQUAL(-0.6, to_double(pl.state().steer_rad), tol<S>());
}

}  // namespace

// Direct steering: rate clip and both end stops, in each Scalar.
TEST(BicyclePlantEdges, EndStopsDouble) { check_end_stops_direct<double>(); }
TEST(BicyclePlantEdges, EndStopsFloat) { check_end_stops_direct<float>(); }
TEST(BicyclePlantEdges, EndStopsFixed) {
  check_end_stops_direct<Fixed>();
  CHECK(m::arith_status<Fixed>() == Status::Ok);
}
// Servo steering: the setpoint's limit stops it only while the rate pushes outward, each Scalar.
TEST(BicyclePlantEdges, ServoSetpointLimitDouble) { check_servo_setpoint_limit<double>(); }
TEST(BicyclePlantEdges, ServoSetpointLimitFloat) { check_servo_setpoint_limit<float>(); }
TEST(BicyclePlantEdges, ServoSetpointLimitFixed) {
  check_servo_setpoint_limit<Fixed>();
  CHECK(m::arith_status<Fixed>() == Status::Ok);
}

namespace {

/// Acceleration lag tau = 0.1 with a step a_c from rest of the actuator: a(t) = a_c (1 - e^(-t/tau)),
/// v(t) = v0 + a_c (t - tau (1 - e^(-t/tau))). Forward: a_c = 10 clipped to 4 from v0 = 1. Reverse
/// (gear -1, v0 = -0.5): a_c = +2 brakes; v reaches 0 (at t* with 2 (t - 0.1 (1 - e^(-10 t))) = 0.5)
/// and stays there while the lag state keeps rising toward 2.
template <class S, std::size_t Cap = 0>
void check_accel_lag() {
  loop::BicyclePlant<S, Cap> pl;
  loop::BicyclePlantParams<S> p;
  p.tau_accel_s = sc<S>(0.1);
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(p)));
  loop::BicyclePlantState<S> s{};
  s.v_m_s = sc<S>(1);
  pl.reset(s);
  advance_n(pl, cmd<S>(0, 10), 20);
  const double t = 0.2, tau = 0.1, e = std::exp(-t / tau);
  DOUBLES_EQUAL(4 * (1 - e), to_double(pl.state().accel_m_s2), 1e-7 + tol<S>());
  DOUBLES_EQUAL(1 + 4 * (t - tau * (1 - e)), to_double(pl.state().v_m_s), 1e-8 + tol<S>());

  s = loop::BicyclePlantState<S>{};
  s.gear = -1;
  s.v_m_s = sc<S>(-0.5);
  pl.reset(s);
  advance_n(pl, cmd<S>(0, 2, -1), 20);  // at 0.2 s: v = -0.5 + 2 (0.2 - 0.1 (1 - e^-2)) = -0.2271
  DOUBLES_EQUAL(-0.5 + 2 * (t - tau * (1 - e)), to_double(pl.state().v_m_s), 1e-8 + tol<S>());
  advance_n(pl, cmd<S>(0, 2, -1), 30);
  DOUBLES_EQUAL(0.0, to_double(pl.state().v_m_s), 0.0);
  LONGS_EQUAL(-1, int(pl.state().gear));
  DOUBLES_EQUAL(2 * (1 - std::exp(-0.5 / tau)), to_double(pl.state().accel_m_s2), 1e-7 + tol<S>());
}

}  // namespace

// Acceleration lag forward (with the clip) and braking in reverse to a stop, in each Scalar.
TEST(BicyclePlantEdges, AccelLagDouble) { check_accel_lag<double>(); }
TEST(BicyclePlantEdges, AccelLagFloat) { check_accel_lag<float>(); }
TEST(BicyclePlantEdges, AccelLagFixed) {
  check_accel_lag<Fixed>();
  CHECK(m::arith_status<Fixed>() == Status::Ok);
}

namespace {

/// Dead times ds (steering) and da (acceleration), either may be 0: from v0 = 1, rate/accel +1
/// for 0.1 s, then -1 for 0.1 s. Each channel sees +1 over [d, 0.1 + d] and -1 over [0.1 + d, 0.2]:
/// phi(0.1) = 0.1 - ds, v(0.1) = 1 + 0.1 - da; phi(0.2) = 0.1 - (0.1 - ds) = ds, v(0.2) = 1 + da.
template <std::size_t Cap>
void check_dead_times(double ds, double da) {
  loop::BicyclePlant<double, Cap> pl;
  loop::BicyclePlantParams<double> p;
  p.delay_steer_s = ds;
  p.delay_accel_s = da;
  p.substeps = 3;  // 3.33 ms sub-steps: 30 and 50 ms are sub-step bounds, 31, 32 and 47 ms are inside
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(p)));
  loop::BicyclePlantState<double> s{};
  s.v_m_s = 1.0;
  pl.reset(s);
  for (int k = 0; k < 10; ++k) CHECK_EQUAL(int(Status::Ok), int(pl.advance(cmd<double>(1, 1), 0.01)));
  DOUBLES_EQUAL(0.1 - ds, pl.state().steer_rad, 1e-12);
  DOUBLES_EQUAL(1.0 + (0.1 - da), pl.state().v_m_s, 1e-12);
  for (int k = 0; k < 10; ++k) CHECK_EQUAL(int(Status::Ok), int(pl.advance(cmd<double>(-1, -1), 0.01)));
  // From 0.1 + d on the second command: +1 over [d, 0.1 + d], -1 over [0.1 + d, 0.2].
  DOUBLES_EQUAL(0.1 - (0.1 - ds), pl.state().steer_rad, 1e-12);
  DOUBLES_EQUAL(1.0 + 0.1 - (0.1 - da), pl.state().v_m_s, 1e-12);
  CHECK(pl.delay_line_size() >= 1);
  CHECK(pl.delay_line_size() <= 2);  // the first command is pruned once both channels passed it
}

}  // namespace

// Dead times on the steering only, the acceleration only and both (different), at the
// delay-line capacities the suite instantiates (4, 64 and sim's 1024).
TEST(BicyclePlantEdges, DeadTimesPerChannel) {
  check_dead_times<4>(0.03, 0.0);
  check_dead_times<4>(0.0, 0.05);
  check_dead_times<4>(0.03, 0.05);
  check_dead_times<64>(0.03, 0.0);
  check_dead_times<64>(0.0, 0.05);
  check_dead_times<64>(0.05, 0.03);
  check_dead_times<1024>(0.03, 0.0);
  check_dead_times<1024>(0.0, 0.05);
  check_dead_times<1024>(0.03, 0.05);
}

// NotFinite names no component, but each one is checked: y alone non-finite (x stays finite).
TEST(BicyclePlantEdges, NotFiniteFromY) {
  loop::BicyclePlant<double> d;
  CHECK_EQUAL(int(Status::Ok), int(d.configure(loop::BicyclePlantParams<double>{})));
  loop::BicyclePlantState<double> s{};
  s.v_m_s = 1.0;
  s.y_m = std::numeric_limits<double>::quiet_NaN();
  d.reset(s);
  CHECK_EQUAL(int(Status::NotFinite), int(d.advance(cmd<double>(0, 0), 0.01)));
  DOUBLES_EQUAL(0.01, d.state().x_m, 1e-15);

  loop::BicyclePlant<float> f;
  CHECK_EQUAL(int(Status::Ok), int(f.configure(loop::BicyclePlantParams<float>{})));
  loop::BicyclePlantState<float> sf{};
  sf.v_m_s = 1.0f;
  sf.y_m = std::numeric_limits<float>::quiet_NaN();
  f.reset(sf);
  CHECK_EQUAL(int(Status::NotFinite), int(f.advance(cmd<float>(0, 0), 0.01f)));
  sf.y_m = 0.0f;
  sf.x_m = std::numeric_limits<float>::infinity();
  f.reset(sf);
  CHECK_EQUAL(int(Status::NotFinite), int(f.advance(cmd<float>(0, 0), 0.01f)));

  loop::BicyclePlant<Fixed> q;
  CHECK_EQUAL(int(Status::Ok), int(q.configure(loop::BicyclePlantParams<Fixed>{})));
  loop::BicyclePlantState<Fixed> sq{};
  sq.v_m_s = Fixed(1);
  sq.y_m = Fixed::inf();
  q.reset(sq);
  CHECK_EQUAL(int(Status::NotFinite), int(q.advance(cmd<Fixed>(0, 0), Fixed(0.01))));
  DOUBLES_EQUAL(0.01, to_double(q.state().x_m), 1e-8);
  sq.y_m = Fixed(0);
  sq.x_m = Fixed::inf();
  q.reset(sq);
  CHECK_EQUAL(int(Status::NotFinite), int(q.advance(cmd<Fixed>(0, 0), Fixed(0.01))));
  m::clear_arith_status<Fixed>();
}

namespace {

/// The heading overflows while x and y stay finite: v = 10, phi = 0.6 and the wheelbase
/// L = 10 tan(0.6) / R make psi' = R = max/4 in every RK4 stage (phi and v held); each stage is
/// finite (its heading ~ h R / 2, cos finite) but k1 + 2 k2 + 2 k3 = 5 R exceeds the largest
/// value, so psi is non-finite after the one sub-step: NotFinite with x and y finite.
template <class S, std::size_t Cap = 0>
void check_heading_overflow() {
  const double big = to_double(ScalarTraits<S>::max());
  loop::BicyclePlant<S, Cap> pl;
  loop::BicyclePlantParams<S> p;
  p.wheelbase_m = sc<S>(10 * std::tan(0.6) / (big / 4));
  p.substeps = 1;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(p)));
  loop::BicyclePlantState<S> s{};
  s.v_m_s = sc<S>(10);
  s.steer_rad = sc<S>(0.6);
  pl.reset(s);
  CHECK_EQUAL(int(Status::NotFinite), int(pl.advance(cmd<S>(0, 0), sc<S>(0.001))));
  CHECK(m::isfinite(pl.state().x_m));
  CHECK(m::isfinite(pl.state().y_m));
  CHECK_FALSE(m::isfinite(pl.state().psi_rad));
  m::clear_arith_status<S>();
}

/// The speed overflows while the position stays finite: max_accel = A = max/4 commanded from
/// rest, one sub-step h = 1 ms: v = h/6 (A + 2A + 2A + A) overflows in the sum, while
/// x = h/6 (0 + 2 (h/2) A + 2 (h/2) A + h A) = h^2 A / 2 is finite; y and psi stay 0: NotFinite.
template <class S, std::size_t Cap = 0>
void check_speed_overflow() {
  const double a = to_double(ScalarTraits<S>::max()) / 4;
  loop::BicyclePlant<S, Cap> pl;
  loop::BicyclePlantParams<S> p;
  p.max_accel_m_s2 = sc<S>(a);
  p.substeps = 1;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(p)));
  pl.reset(loop::BicyclePlantState<S>{});
  CHECK_EQUAL(int(Status::NotFinite), int(pl.advance(cmd<S>(0, a), sc<S>(0.001))));
  CHECK_FALSE(m::isfinite(pl.state().v_m_s));
  DOUBLES_EQUAL(1e-6 * a / 2, to_double(pl.state().x_m), 1e-5 * 1e-6 * a);
  DOUBLES_EQUAL(0.0, to_double(pl.state().y_m), 0.0);
  DOUBLES_EQUAL(0.0, to_double(pl.state().psi_rad), 0.0);
  m::clear_arith_status<S>();
}

}  // namespace

// Heading overflow is NotFinite with x, y finite, in each Scalar (and a delay-line plant).
TEST(BicyclePlantEdges, NotFiniteFromHeadingOverflow) {
  check_heading_overflow<double>();
  check_heading_overflow<double, 64>();
  check_heading_overflow<float>();
  check_heading_overflow<Fixed>();
}
// Speed overflow is NotFinite with the position finite, in each Scalar (and a delay-line plant).
TEST(BicyclePlantEdges, NotFiniteFromSpeedOverflow) {
  check_speed_overflow<double>();
  check_speed_overflow<double, 64>();
  check_speed_overflow<double, 1024>();
  check_speed_overflow<float>();
  check_speed_overflow<Fixed>();
}

// The delay-line plants (capacities 4, 64 and sim's 1024) without a dead time behave as the
// plain one: reset clipping, gear interlock, end stops, servo limit, acceleration lag, and
// NotFinite on a heading or speed overflow.
TEST(BicyclePlantEdges, DelayLinePlantsWithoutDeadTime) {
  check_reset<double, 4>();
  check_end_stops_direct<double, 4>();
  check_servo_setpoint_limit<double, 4>();
  check_accel_lag<double, 4>();
  check_speed_overflow<double, 4>();
  check_heading_overflow<double, 4>();
  check_heading_overflow<double, 1024>();
  check_reset<double, 64>();
  check_reset<double, 1024>();
  check_gear_and_safe_command<double, 4>(std::numeric_limits<double>::quiet_NaN());
  check_gear_and_safe_command<double, 64>(std::numeric_limits<double>::quiet_NaN());
  check_gear_and_safe_command<double, 1024>(std::numeric_limits<double>::infinity());
  check_end_stops_direct<double, 64>();
  check_end_stops_direct<double, 1024>();
  check_servo_setpoint_limit<double, 64>();
  check_servo_setpoint_limit<double, 1024>();
  check_accel_lag<double, 64>();
  check_accel_lag<double, 1024>();
}

// Switches inside a sub-step (3.33 ms sub-steps, dead times 32 and 31 ms, both switches in the
// sub-step [30, 33.3] ms, in either order): the sub-step is split at each one, so the ramps
// start exactly d late: phi(0.1) = 0.1 - ds, v(0.1) = 1 + 0.1 - da to rounding; likewise each
// delay alone (47 ms inside [46.7, 50] ms).
TEST(BicyclePlantEdges, DeadTimeSwitchInsideASubStep) {
  const double cases[][2] = {{0.032, 0.031}, {0.031, 0.032}, {0.047, 0.0}, {0.0, 0.047}, {0.032, 0.032}};
  for (const auto& d : cases) {
    check_dead_times<4>(d[0], d[1]);
    check_dead_times<64>(d[0], d[1]);
    check_dead_times<1024>(d[0], d[1]);
  }
}

// Dead time with lags in reverse: gear -1 from v0 = -1, accel lag 0.1 s behind a 50 ms dead
// time, steering servo lag 0.2 s behind 100 ms; a = +2 (braking) and xi = -0.4 from t = 0.
// At t = 0.3 s: v = -1 + 2 (t_a - 0.1 (1 - e^(-t_a/0.1))), t_a = 0.25; phi = -0.4 (t_s - 0.2 (1 -
// e^(-t_s/0.2))), t_s = 0.2; accel = 2 (1 - e^(-2.5)).
TEST(BicyclePlantEdges, DeadTimeAndLagsInReverse) {
  loop::BicyclePlant<double, 64> pl;
  loop::BicyclePlantParams<double> p;
  p.tau_accel_s = 0.1;
  p.delay_accel_s = 0.05;
  p.tau_steer_s = 0.2;
  p.delay_steer_s = 0.1;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(p)));
  loop::BicyclePlantState<double> s{};
  s.gear = -1;
  s.v_m_s = -1.0;
  pl.reset(s);
  advance_n(pl, cmd<double>(-0.4, 2, -1), 30);
  const double ta = 0.25, ts = 0.2;
  DOUBLES_EQUAL(-1 + 2 * (ta - 0.1 * (1 - std::exp(-ta / 0.1))), pl.state().v_m_s, 1e-9);
  DOUBLES_EQUAL(2 * (1 - std::exp(-ta / 0.1)), pl.state().accel_m_s2, 1e-9);
  DOUBLES_EQUAL(-0.4 * (ts - 0.2 * (1 - std::exp(-ts / 0.2))), pl.state().steer_rad, 1e-9);
  LONGS_EQUAL(-1, int(pl.state().gear));
  // The braking goes on until the stop; it does not roll forward (t_a with v = 0 is ~0.59 s).
  advance_n(pl, cmd<double>(-0.4, 2, -1), 70);
  DOUBLES_EQUAL(0.0, pl.state().v_m_s, 0.0);
}

namespace {

/// A non-finite x or y alone (the other components stay finite) is NotFinite.
template <std::size_t Cap>
void check_not_finite_xy() {
  loop::BicyclePlant<double, Cap> pl;
  CHECK_EQUAL(int(Status::Ok), int(pl.configure(loop::BicyclePlantParams<double>{})));
  loop::BicyclePlantState<double> s{};
  s.v_m_s = 1.0;
  s.y_m = std::numeric_limits<double>::infinity();
  pl.reset(s);
  CHECK_EQUAL(int(Status::NotFinite), int(pl.advance(cmd<double>(0, 0), 0.01)));
  DOUBLES_EQUAL(0.01, pl.state().x_m, 1e-15);
  s.y_m = 0.0;
  s.x_m = std::numeric_limits<double>::quiet_NaN();
  pl.reset(s);
  CHECK_EQUAL(int(Status::NotFinite), int(pl.advance(cmd<double>(0, 0), 0.01)));
  DOUBLES_EQUAL(0.0, pl.state().y_m, 0.0);
}

}  // namespace

// x or y alone non-finite is NotFinite, on the plain plant and each delay-line capacity.
TEST(BicyclePlantEdges, NotFiniteFromXOrYPerCapacity) {
  check_not_finite_xy<0>();
  check_not_finite_xy<4>();
  check_not_finite_xy<64>();
  check_not_finite_xy<1024>();
}
