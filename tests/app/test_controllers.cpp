// Pins the controllers' step: configuration checks, saturation of every command, the
// safe command on bad input, and feed-forward on a reference the vehicle already follows
// exactly; the product (app::TrackingController) and, through eval::AnyController, every
// controller the simulator runs, double, float and Fixed (Q31.32).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "analytic_refs.hpp"
#include "scalar_testing.hpp"
#include "ztrack/app/tracking_controller.hpp"
#include "ztrack/eval/any_controller.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using zt_test::CircleRef;
using zt_test::LineRef;
using ztrack_test::to_double;

namespace {

const app::ControllerType kAll[] = {app::ControllerType::ZeroErrorEps, app::ControllerType::PlainEps,
                                    app::ControllerType::PurePursuit, app::ControllerType::Stanley};

template <class S>
app::ControllerParams<S> params(app::ControllerType t) {
  app::ControllerParams<S> p;
  p.controller = t;
  p.period_us = 10000;
  p.vehicle.wheelbase_m = S(2.5);
  p.vehicle.max_steer_rad = S(0.6);
  p.vehicle.max_steer_rate_rad_s = S(2.0);
  p.vehicle.max_accel_m_s2 = S(4.0);
  p.vehicle.brake_accel_m_s2 = S(2.0);
  return p;
}

template <class S>
void check_within_limits(const app::ControllerOutput<S>& o, const app::ControllerParams<S>& p) {
  CHECK(m::isfinite(o.cmd.steer_rad) && m::isfinite(o.cmd.steer_rate_rad_s) && m::isfinite(o.cmd.accel_m_s2));
  CHECK(m::abs(o.cmd.steer_rad) <= p.vehicle.max_steer_rad);
  CHECK(m::abs(o.cmd.steer_rate_rad_s) <= p.vehicle.max_steer_rate_rad_s);
  CHECK(m::abs(o.cmd.accel_m_s2) <= p.vehicle.max_accel_m_s2);
}

}  // namespace

TEST_GROUP(Controllers){};

TEST(Controllers, NamesRoundTrip) {
  for (app::ControllerType t : kAll) {
    app::ControllerType back = app::ControllerType::Stanley;
    CHECK(app::parse_controller_type(app::to_string(t), back));
    CHECK_EQUAL(int(t), int(back));
  }
  app::ControllerType u = app::ControllerType::PlainEps;
  CHECK_FALSE(app::parse_controller_type("lqr", u));
  CHECK_EQUAL(int(app::ControllerType::PlainEps), int(u));
  app::Discretisation d = app::Discretisation::Zoh;
  CHECK(app::parse_discretisation("midpoint", d));
  CHECK_EQUAL(int(app::Discretisation::Midpoint), int(d));
  CHECK_FALSE(app::parse_discretisation("euler", d));
}

TEST(Controllers, RejectsBadConfiguration) {
  app::TrackingController<double, LineRef<double>> a;
  app::ControllerParams<double> p = params<double>(app::ControllerType::ZeroErrorEps);
  p.period_us = 0;
  CHECK_EQUAL(int(Status::InvalidArgument), int(a.configure(p)));
  p = params<double>(app::ControllerType::ZeroErrorEps);
  p.eps.eps_m = 0.0;
  CHECK_EQUAL(int(Status::InvalidArgument), int(a.configure(p)));
  p = params<double>(app::ControllerType::ZeroErrorEps);
  p.vehicle.max_steer_rad = 2.0;  // beyond pi/2
  CHECK_EQUAL(int(Status::InvalidArgument), int(a.configure(p)));
  p = params<double>(app::ControllerType::ZeroErrorEps);
  p.vehicle.wheelbase_m = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(int(Status::InvalidArgument), int(a.configure(p)));
  CHECK_FALSE(a.configured());
  // Unconfigured: start refused, step gives the safe command.
  LineRef<double> ref;
  CHECK_EQUAL(int(Status::NotReady), int(a.start(ref, 0)));
  const app::ControllerOutput<double> o = a.step(0, app::Measurement<double>{0, 0, 0, 5, 0.1});
  CHECK_EQUAL(int(Status::NotReady), int(o.status));
  DOUBLES_EQUAL(0.0, o.cmd.steer_rate_rad_s, 0.0);
  CHECK(o.cmd.accel_m_s2 < 0.0);
  DOUBLES_EQUAL(0.1, o.cmd.steer_rad, 0.0);
}

template <class S>
static void nan_input_is_safe() {
  // Fixed has no NaN: its non-finite value is the saturation value +-inf (ztrack_test::not_finite).
  const S nan = ztrack_test::not_finite<S>();
  const S inf = ztrack_test::not_finite<S>();
  for (app::ControllerType t : kAll) {
    LineRef<S> ref;
    eval::AnyController<S, LineRef<S>> a;
    const app::ControllerParams<S> p = params<S>(t);
    CHECK_EQUAL(int(Status::Ok), int(a.configure(p)));
    CHECK_EQUAL(int(Status::Ok), int(a.start(ref, 1000000)));
    CHECK_EQUAL(std::int64_t(10000), a.period_us());
    const app::Measurement<S> bad[] = {{nan, S(0), S(0), S(5), S(0)},
                                       {S(0), inf, S(0), S(5), S(0)},
                                       {S(0), S(0), nan, S(5), S(0)},
                                       {S(0), S(0), S(0), -inf, S(0)},
                                       {S(0), S(0), S(0), S(5), nan}};
    for (const app::Measurement<S>& mm : bad) {
      const app::ControllerOutput<S> o = a.step(1000000, mm);
      CHECK_EQUAL(int(Status::NotFinite), int(o.status));
      check_within_limits(o, p);
      DOUBLES_EQUAL(0.0, to_double(o.cmd.steer_rate_rad_s), 0.0);
      DOUBLES_EQUAL(-2.0, to_double(o.cmd.accel_m_s2), 0.0);
    }
    // Before t0: refused, safe.
    const app::ControllerOutput<S> early = a.step(0, app::Measurement<S>{S(0), S(0), S(0), S(5), S(0.2)});
    CHECK_EQUAL(int(Status::OutOfRange), int(early.status));
    DOUBLES_EQUAL(0.2, to_double(early.cmd.steer_rad), 1e-7);
    DOUBLES_EQUAL(0.0, to_double(early.cmd.steer_rate_rad_s), 0.0);
  }
}
TEST(Controllers, NonFiniteInputGivesSafeCommandDouble) { nan_input_is_safe<double>(); }
TEST(Controllers, NonFiniteInputGivesSafeCommandFloat) { nan_input_is_safe<float>(); }
TEST(Controllers, NonFiniteInputGivesSafeCommandFixed) { nan_input_is_safe<Fixed>(); }

// Far off the reference, every controller saturates and stays within every limit,
// and the steering angle is never driven past max_steer within the period.
template <class S>
static void saturation() {
  for (app::ControllerType t : kAll) {
    for (app::Discretisation d : {app::Discretisation::Zoh, app::Discretisation::Midpoint}) {
      LineRef<S> ref;
      eval::AnyController<S, LineRef<S>> a;
      app::ControllerParams<S> p = params<S>(t);
      p.discretisation = d;
      CHECK_EQUAL(int(Status::Ok), int(a.configure(p)));
      CHECK_EQUAL(int(Status::Ok), int(a.start(ref, 0)));
      const app::Measurement<S> cases[] = {{S(-5), S(-40), S(0.3), S(1), S(0)},
                                           {S(10), S(30), S(-1.0), S(8), S(0.6)},
                                           {S(10), S(30), S(-1.0), S(8), S(-0.6)},
                                           {S(0), S(0), S(3.0), S(0), S(0)},
                                           {S(80), S(0), S(0), S(20), S(0.59)}};
      bool any_steer_sat = false, any_accel_sat = false;
      for (const app::Measurement<S>& mm : cases) {
        const app::ControllerOutput<S> o = a.step(500000, mm);
        check_within_limits(o, p);
        any_steer_sat = any_steer_sat || o.diag.steer_saturated;
        any_accel_sat = any_accel_sat || o.diag.accel_saturated;
        // End-of-period angle consistent with the rate.
        const double end = to_double(mm.steer_rad) + to_double(o.cmd.steer_rate_rad_s) * 0.01;
        CHECK(std::fabs(end) <= 0.6 + 1e-6);
      }
      CHECK(any_steer_sat);
      CHECK(any_accel_sat);
    }
  }
}
TEST(Controllers, CommandsAreSaturatedDouble) { saturation<double>(); }
TEST(Controllers, CommandsAreSaturatedFloat) { saturation<float>(); }
TEST(Controllers, CommandsAreSaturatedFixed) { saturation<Fixed>(); }

// On a circle of radius 10 at 5 m/s with the exact steady steering angle, the
// zero-error tracker needs no correction: a = 0, xi = 0 and error 0 (the reference is
// stationary in the turning frame). ZOH: exact to rounding. Midpoint: the feed-forward is
// the mean acceleration over the hold interval, which on the circle differs from the
// instantaneous one by |qdd| (omega T)^2 / 24 ~ 3e-6 m/s^2, so its tolerance is 1e-5.
template <class S>
static void feed_forward_on_circle(double tol) {
  for (app::Discretisation d : {app::Discretisation::Zoh, app::Discretisation::Midpoint}) {
    CircleRef<S> ref;
    app::TrackingController<S, CircleRef<S>> a;
    app::ControllerParams<S> p = params<S>(app::ControllerType::ZeroErrorEps);
    p.discretisation = d;
    CHECK_EQUAL(int(Status::Ok), int(a.configure(p)));
    CHECK_EQUAL(int(Status::Ok), int(a.start(ref, 0)));
    const double t = 2.0, w = 0.5;
    const app::Measurement<S> mm{S(10 * std::cos(w * t)), S(10 * std::sin(w * t)),
                                 S(w * t + M_PI / 2), S(5), S(std::atan(0.25))};
    const app::ControllerOutput<S> o = a.step(2000000, mm);
    CHECK_EQUAL(int(Status::Ok), int(o.status));
    CHECK(o.diag.in_proven_region);
    const double tc = d == app::Discretisation::Zoh ? tol : std::max(tol, 1e-5);
    DOUBLES_EQUAL(0.0, to_double(o.diag.error_m), 1e2 * tol);
    DOUBLES_EQUAL(0.0, to_double(o.cmd.accel_m_s2), tc);
    DOUBLES_EQUAL(0.0, to_double(o.cmd.steer_rate_rad_s), tc);
    DOUBLES_EQUAL(std::atan(0.25), to_double(o.cmd.steer_rad), tc);
    // The eps-trajectory point is eps ahead of x_r along its heading.
    DOUBLES_EQUAL(5.0, ztrack_test::norm2(o.diag.q_eps_r_m - o.diag.x_r_m), 1e2 * tol);
  }
}
TEST(Controllers, FeedForwardOnCircleDouble) { feed_forward_on_circle<double>(1e-9); }
TEST(Controllers, FeedForwardOnCircleFloat) { feed_forward_on_circle<float>(2e-4); }
// Fixed: the tolerance in ulps of Q31.32 (2^-32 = 2.3e-10, absolute). The measurement is rounded
// once per field (0.5 ulp); the step's products, sin/cos and sqrt (each <= 2 ulp, docs/fixed-point.md)
// on terms <= v^2 / eps = 5 and the divisions by eps (5 m), v (5 m/s) and L (2.5 m) leave the
// ZOH feed-forward within ~32 ulp: tol 64 ulp = 1.5e-8 (measured: accel 14 ulp, steering rate
// 2 ulp, steering angle 0.35 ulp). The midpoint's bound is the analytic 1e-5 above (measured
// 1.3e-6), as for the other Scalars.
TEST(Controllers, FeedForwardOnCircleFixed) {
  feed_forward_on_circle<Fixed>(64.0 * ztrack_test::resolution<Fixed>());
}

// Plain eps-tracking on the same circle: the eps-point is the one put on x_r, so the
// rear axle on the circle is eps away from where plain eps wants it -> it commands.
TEST(Controllers, PlainEpsTargetsTheReferenceItself) {
  CircleRef<double> ref;
  app::TrackingController<double, CircleRef<double>> a;
  CHECK_EQUAL(int(Status::Ok), int(a.configure(params<double>(app::ControllerType::PlainEps))));
  CHECK_EQUAL(int(Status::Ok), int(a.start(ref, 0)));
  const app::ControllerOutput<double> o = a.step(0, app::Measurement<double>{10, 0, M_PI / 2, 5, std::atan(0.25)});
  DOUBLES_EQUAL(0.0, (o.diag.q_eps_r_m - o.diag.x_r_m).norm(), 1e-12);
  CHECK((o.diag.q_eps_m - o.diag.q_eps_r_m).norm() > 4.0);
}

// Geometric trackers on the line with the vehicle on it at speed: steering zero,
// speed loop zero, error zero; behind by 1 m along track: accelerates by k_v k_s.
TEST(Controllers, GeometricSpeedLoop) {
  for (app::ControllerType t : {app::ControllerType::PurePursuit, app::ControllerType::Stanley}) {
    LineRef<double> ref;
    eval::AnyController<double, LineRef<double>> a;
    const app::ControllerParams<double> p = params<double>(t);
    const eval::BaselineParams<double> b;
    CHECK_EQUAL(int(Status::Ok), int(a.configure(p, b)));
    CHECK_EQUAL(int(Status::Ok), int(a.start(ref, 0)));
    app::ControllerOutput<double> o = a.step(1000000, app::Measurement<double>{5, 0, 0, 5, 0});
    CHECK_EQUAL(int(Status::Ok), int(o.status));
    DOUBLES_EQUAL(0.0, o.cmd.steer_rad, 1e-9);
    DOUBLES_EQUAL(0.0, o.cmd.accel_m_s2, 1e-9);
    DOUBLES_EQUAL(0.0, o.diag.error_m, 1e-12);
    o = a.step(1010000, app::Measurement<double>{4.05, 0, 0, 5, 0});
    DOUBLES_EQUAL(b.speed.k_v_per_s * b.speed.k_s_per_s * 1.0, o.cmd.accel_m_s2, 1e-9);
    DOUBLES_EQUAL(1.0, o.diag.error_m, 1e-9);
  }
}

// The product runs the eps tracker only: a baseline's type is refused (the ECU cannot be
// configured with pure pursuit or Stanley), and AnyController gives the safe command, not
// the previous controller's, once a configure() has failed.
TEST(Controllers, ProductRefusesTheBaselinesTypes) {
  LineRef<double> ref;
  app::TrackingController<double, LineRef<double>> a;
  for (app::ControllerType t : {app::ControllerType::PurePursuit, app::ControllerType::Stanley}) {
    CHECK_EQUAL(int(Status::InvalidArgument), int(a.configure(params<double>(t))));
    CHECK_FALSE(a.configured());
  }
  eval::AnyController<double, LineRef<double>> any;
  CHECK_EQUAL(int(Status::Ok), int(any.configure(params<double>(app::ControllerType::ZeroErrorEps))));
  CHECK_EQUAL(int(Status::Ok), int(any.start(ref, 0)));
  CHECK_EQUAL(int(Status::Ok), int(any.step(1000000, app::Measurement<double>{5, 0, 0, 5, 0}).status));
  eval::BaselineParams<double> bad;
  bad.speed.k_v_per_s = -1.0;
  CHECK_EQUAL(int(Status::InvalidArgument), int(any.configure(params<double>(app::ControllerType::Stanley), bad)));
  const app::ControllerOutput<double> o = any.step(1010000, app::Measurement<double>{5, 0, 0, 5, 0.1});
  CHECK_EQUAL(int(Status::NotReady), int(o.status));
  DOUBLES_EQUAL(0.1, o.cmd.steer_rad, 0.0);
  DOUBLES_EQUAL(-2.0, o.cmd.accel_m_s2, 0.0);
}

// The product and AnyController (the simulator's dispatcher) give the same command, bit
// for bit, for both eps variants and both discretisations.
TEST(Controllers, DispatcherGivesTheProductsCommand) {
  CircleRef<double> ref;
  for (app::ControllerType t : {app::ControllerType::ZeroErrorEps, app::ControllerType::PlainEps}) {
    for (app::Discretisation d : {app::Discretisation::Zoh, app::Discretisation::Midpoint}) {
      app::ControllerParams<double> p = params<double>(t);
      p.discretisation = d;
      app::TrackingController<double, CircleRef<double>> a;
      eval::AnyController<double, CircleRef<double>> b;
      CHECK_EQUAL(int(Status::Ok), int(a.configure(p)));
      CHECK_EQUAL(int(Status::Ok), int(b.configure(p)));
      a.start(ref, 0);
      b.start(ref, 0);
      const app::Measurement<double> mm{9.5, 1.0, 1.7, 4.0, 0.2};
      const app::ControllerOutput<double> oa = a.step(1500000, mm);
      const app::ControllerOutput<double> ob = b.step(1500000, mm);
      CHECK_EQUAL(int(oa.status), int(ob.status));
      CHECK(oa.cmd.steer_rad == ob.cmd.steer_rad);
      CHECK(oa.cmd.steer_rate_rad_s == ob.cmd.steer_rate_rad_s);
      CHECK(oa.cmd.accel_m_s2 == ob.cmd.accel_m_s2);
    }
  }
}
