// Refusals and rare branches of the evaluation baselines (eval::GeometricController through
// pure pursuit, Stanley and a stub law), the variant wrapper eval::AnyController, the command
// saturation (app/command_saturation.hpp), the geometric laws and the bicycle mapping's checks.
#include <cmath>
#include <cstdint>
#include <limits>

#include "scalar_testing.hpp"
#include "ztrack/app/command_saturation.hpp"
#include "ztrack/control/bicycle_mapping.hpp"
#include "ztrack/control/pure_pursuit.hpp"
#include "ztrack/control/stanley.hpp"
#include "ztrack/eval/any_controller.hpp"
#include "ztrack/eval/geometric_controller.hpp"
#include "ztrack/eval/pure_pursuit_controller.hpp"
#include "ztrack/eval/stanley_controller.hpp"
#include "ztrack/math/fixed.hpp"
#include "ztrack/math/fixed_eigen.hpp"

#include "CppUTest/TestHarness.h"  // last: its leak detector redefines new

using namespace ztrack;
using ztrack_test::not_finite;
using ztrack_test::to_double;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/// Line along +x at 5 m/s, x_r(t) = (5 t, 0), defined for t in [0, t_end_s] (OutOfRange outside).
template <class S>
struct EndLine {
  S t_end_s{S(10)};
  Status evaluate(S t, ReferenceDerivatives<S>& d) const {
    if (t < S(0) || t > t_end_s) return Status::OutOfRange;
    d.p_m = Vec2<S>(S(5) * t, S(0));
    d.v_m_s = Vec2<S>(S(5), S(0));
    d.a_m_s2.setZero();
    d.j_m_s3.setZero();
    return Status::Ok;
  }
};
using Ref = EndLine<double>;

app::ControllerParams<double> params(app::ControllerType t) {
  app::ControllerParams<double> p;
  p.controller = t;
  p.period_us = 10000;
  p.vehicle.wheelbase_m = 2.5;
  p.vehicle.max_steer_rad = 0.6;
  p.vehicle.max_steer_rate_rad_s = 2.0;
  p.vehicle.max_accel_m_s2 = 4.0;
  p.vehicle.brake_accel_m_s2 = 2.0;
  return p;
}

/// The safe command of command_saturation.hpp for status `why`: angle held, rate 0, braking.
void check_safe(const app::ControllerOutput<double>& o, Status why, double held, double accel, int gear) {
  CHECK_EQUAL(int(why), int(o.status));
  DOUBLES_EQUAL(held, o.cmd.steer_rad, 0.0);
  DOUBLES_EQUAL(0.0, o.cmd.steer_rate_rad_s, 0.0);
  DOUBLES_EQUAL(accel, o.cmd.accel_m_s2, 0.0);
  CHECK_EQUAL(gear, int(o.cmd.gear));
}

/// A stub steering law for GeometricController: returns whatever the test sets (status,
/// angle), records the hint it was called with; refuses configure when `refuse`.
struct StubGains {
  bool refuse{false};
};
struct StubSteer {
  static StubGains gains;
  static Status status;
  static double steer;
  static double last_hint;
  Status configure(const StubGains& g, double, double) const {
    return g.refuse ? Status::InvalidArgument : Status::Ok;
  }
  control::GeometricSteer<double> step(const Ref&, double hint, double, const Vec2<double>&, double,
                                       double) const {
    last_hint = hint;
    control::GeometricSteer<double> g;
    g.status = status;
    g.steer_rad = steer;
    g.nearest.t_s = 4.25;
    g.nearest.tangent = Vec2<double>(1.0, 0.0);
    return g;
  }
};
StubGains StubSteer::gains{};
Status StubSteer::status = Status::Ok;
double StubSteer::steer = 0.0;
double StubSteer::last_hint = -1.0;
struct StubLaw {
  using Steer = StubSteer;
  static const StubGains& gains(const eval::BaselineParams<double>&) { return StubSteer::gains; }
  static Vec2<double> control_point(const Steer&, const Vec2<double>& rear_m, double) { return rear_m; }
};

}  // namespace

TEST_GROUP(EvalEdges){};

// GeometricController::configure refuses a non-finite or negative speed-loop gain, a bad period
// or vehicle limit (configure_common) and gains its law refuses; each refusal leaves it unconfigured.
TEST(EvalEdges, GeometricConfigureRefusals) {
  eval::PurePursuitController<double, Ref> pp;
  const app::ControllerParams<double> good = params(app::ControllerType::PurePursuit);
  eval::BaselineParams<double> b;
  b.speed.k_v_per_s = kNaN;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(good, b)));
  b = eval::BaselineParams<double>{};
  b.speed.k_s_per_s = kInf;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(good, b)));
  b = eval::BaselineParams<double>{};
  b.speed.k_s_per_s = -0.1;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(good, b)));
  b = eval::BaselineParams<double>{};
  b.speed.k_s_per_s = kNaN;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(good, b)));
  b = eval::BaselineParams<double>{};
  b.speed.k_v_per_s = -0.1;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(good, b)));
  CHECK_FALSE(pp.configured());
  // Zero gains are allowed (no speed loop).
  b = eval::BaselineParams<double>{};
  b.speed.k_v_per_s = 0.0;
  b.speed.k_s_per_s = 0.0;
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(good, b)));
  CHECK(pp.configured());
  // Period and vehicle limits (configure_common), each boundary.
  app::ControllerParams<double> p = good;
  p.period_us = 1000001;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(p)));
  CHECK_FALSE(pp.configured());
  p.period_us = 1000000;  // 1 s is the longest period accepted
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(p)));
  CHECK_EQUAL(std::int64_t(1000000), pp.period_us());
  p.period_us = -1;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(p)));
  const double bad_accel[] = {kNaN, kInf, 0.0, -1.0};
  for (double v : bad_accel) {
    p = good;
    p.vehicle.max_accel_m_s2 = v;
    CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(p)));
    p = good;
    p.vehicle.brake_accel_m_s2 = v;
    CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(p)));
  }
  p = good;
  p.vehicle.max_steer_rate_rad_s = 0.0;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(p)));
  p = good;
  p.vehicle.v_min_steer_m_s = kNaN;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(p)));
  // The law's own refusal (pure pursuit: l_min must be > 0).
  b = eval::BaselineParams<double>{};
  b.pure_pursuit.l_min_m = 0.0;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(good, b)));
  CHECK_FALSE(pp.configured());
  eval::StanleyController<double, Ref> st;
  b = eval::BaselineParams<double>{};
  b.stanley.k_gain = 0.0;
  CHECK_EQUAL(int(Status::InvalidArgument), int(st.configure(params(app::ControllerType::Stanley), b)));
  b = eval::BaselineParams<double>{};
  b.stanley.search_ahead_s = 0.0;  // empty search window
  CHECK_EQUAL(int(Status::InvalidArgument), int(st.configure(params(app::ControllerType::Stanley), b)));
  CHECK_FALSE(st.configured());
  p = good;
  p.period_us = 20000;
  CHECK_EQUAL(int(Status::Ok), int(st.configure(p)));
  CHECK_EQUAL(std::int64_t(20000), st.params().period_us);
}

// start() before configure() is NotReady; configured but not started, step() gives the safe
// command (NotReady): measured angle held, rate 0, braking forward, or +brake in reverse gear
// when the measured speed is negative.
TEST(EvalEdges, GeometricNotStartedGivesSafeCommand) {
  Ref ref;
  eval::StanleyController<double, Ref> st;
  CHECK_EQUAL(int(Status::NotReady), int(st.start(ref, 0)));
  CHECK_EQUAL(int(Status::Ok), int(st.configure(params(app::ControllerType::Stanley))));
  check_safe(st.step(0, app::Measurement<double>{0, 0, 0, 5, 0.1}), Status::NotReady, 0.1, -2.0, 1);
  check_safe(st.step(0, app::Measurement<double>{0, 0, 0, -1, -0.2}), Status::NotReady, -0.2, 2.0, -1);
  // Measured angle beyond the limit: held at the limit.
  check_safe(st.step(0, app::Measurement<double>{0, 0, 0, 0, 0.9}), Status::NotReady, 0.6, -2.0, 1);
  // A failed configure drops the bound reference too.
  CHECK_EQUAL(int(Status::Ok), int(st.start(ref, 0)));
  CHECK_EQUAL(int(Status::Ok), int(st.step(1000000, app::Measurement<double>{5, 0, 0, 5, 0}).status));
  eval::BaselineParams<double> bad;
  bad.stanley.k_soft_m_s = kNaN;
  CHECK_EQUAL(int(Status::InvalidArgument), int(st.configure(params(app::ControllerType::Stanley), bad)));
  CHECK_EQUAL(int(Status::NotReady), int(st.step(1000000, app::Measurement<double>{5, 0, 0, 5, 0}).status));
}

// Past the reference's end (10 s): the time-indexed point is OutOfRange; just before the end, the
// pure-pursuit goal (l_d = 0.6 * 5 + 2 = 5 m ahead of x = 49.5, beyond the end at 50 m) is not
// found, and the law's OutOfRange reaches the safe command (measured angle 0.05 held).
TEST(EvalEdges, GeometricLookaheadBeyondTheReferencesEnd) {
  Ref ref;
  eval::PurePursuitController<double, Ref> pp;
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(params(app::ControllerType::PurePursuit))));
  CHECK_EQUAL(int(Status::Ok), int(pp.start(ref, 0)));
  check_safe(pp.step(10500000, app::Measurement<double>{52.5, 0, 0, 5, 0.05}), Status::OutOfRange, 0.05, -2.0, 1);
  check_safe(pp.step(9900000, app::Measurement<double>{49.5, 0, 0, 5, 0.05}), Status::OutOfRange, 0.05, -2.0, 1);
  // 2 s before the end the goal exists: on the line, no steering, no speed error.
  const app::ControllerOutput<double> o = pp.step(8000000, app::Measurement<double>{40, 0, 0, 5, 0});
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  DOUBLES_EQUAL(0.0, o.cmd.steer_rad, 1e-12);
  DOUBLES_EQUAL(0.0, o.cmd.accel_m_s2, 1e-12);
  DOUBLES_EQUAL(45.0, o.diag.q_eps_r_m.x(), 1e-6);  // goal l_d = 5 m ahead
}

// Reversing at v = -3: pure pursuit clips the speed at 0 (l_d = l_min = 4 m); 1 m right of the
// line at x = 5 the goal is at distance sqrt(17), i.e. (9, 0): delta = atan(2 L sin(alpha) / l)
// = atan(5 / 17). The speed loop asks a = k_v (v_r - v) = 1 * (5 + 3) = 8, saturated to 4.
TEST(EvalEdges, GeometricPurePursuitReversingClipsTheLookahead) {
  Ref ref;
  eval::PurePursuitController<double, Ref> pp;
  eval::BaselineParams<double> b;
  b.pure_pursuit.l_min_m = 4.0;
  b.speed.k_s_per_s = 0.0;
  app::ControllerParams<double> p = params(app::ControllerType::PurePursuit);
  p.vehicle.max_steer_rate_rad_s = 100.0;  // let the angle be reached within the period
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(p, b)));
  CHECK_EQUAL(int(Status::Ok), int(pp.start(ref, 0)));
  const app::ControllerOutput<double> o = pp.step(1000000, app::Measurement<double>{5, -1, 0, -3, 0});
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  DOUBLES_EQUAL(9.0, o.diag.q_eps_r_m.x(), 1e-6);
  DOUBLES_EQUAL(std::atan(5.0 / 17.0), o.cmd.steer_rad, 1e-7);
  DOUBLES_EQUAL(std::atan(5.0 / 17.0) / 0.01, o.cmd.steer_rate_rad_s, 1e-5);
  DOUBLES_EQUAL(4.0, o.cmd.accel_m_s2, 0.0);
  CHECK(o.diag.accel_saturated);
  CHECK_FALSE(o.diag.steer_saturated);
  DOUBLES_EQUAL(1.0, o.diag.error_m, 1e-12);
}

// A finite speed-loop gain whose product overflows (k_v = 1e308, speed error 5 m/s): a = inf is
// refused with NotFinite, never commanded.
TEST(EvalEdges, GeometricOverflowingSpeedLoopIsNotFinite) {
  Ref ref;
  eval::StanleyController<double, Ref> st;
  eval::BaselineParams<double> b;
  b.speed.k_v_per_s = 1e308;
  CHECK_EQUAL(int(Status::Ok), int(st.configure(params(app::ControllerType::Stanley), b)));
  CHECK_EQUAL(int(Status::Ok), int(st.start(ref, 0)));
  check_safe(st.step(1000000, app::Measurement<double>{5, 0, 0, 0, 0.1}), Status::NotFinite, 0.1, -2.0, 1);
  // The same state at the reference speed has no speed error: a = 0, Ok.
  const app::ControllerOutput<double> o = st.step(1000000, app::Measurement<double>{5, 0, 0, 5, 0});
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  DOUBLES_EQUAL(0.0, o.cmd.accel_m_s2, 0.0);
}

// Through a stub law: a refusal of its gains, its error status, a NaN angle with status Ok
// (NotFinite) and an angle so large that xi = (delta - phi) / T overflows (NotFinite) all give the
// safe command; a good step passes the law's foot-point time on as the next step's hint.
TEST(EvalEdges, GeometricGuardsTheLawsOutput) {
  Ref ref;
  eval::GeometricController<double, Ref, StubLaw> c;
  StubSteer::gains.refuse = true;
  CHECK_EQUAL(int(Status::InvalidArgument), int(c.configure(params(app::ControllerType::PurePursuit))));
  CHECK_FALSE(c.configured());
  StubSteer::gains.refuse = false;
  CHECK_EQUAL(int(Status::Ok), int(c.configure(params(app::ControllerType::PurePursuit))));
  CHECK_EQUAL(int(Status::Ok), int(c.start(ref, 0)));
  const app::Measurement<double> mm{5, 0, 0, 5, 0.1};
  StubSteer::status = Status::ReferenceSpeedTooLow;
  StubSteer::steer = 0.0;
  check_safe(c.step(1000000, mm), Status::ReferenceSpeedTooLow, 0.1, -2.0, 1);
  DOUBLES_EQUAL(1.0, StubSteer::last_hint, 0.0);  // no foot point yet: the clock
  StubSteer::status = Status::Ok;
  StubSteer::steer = kNaN;
  check_safe(c.step(1000000, mm), Status::NotFinite, 0.1, -2.0, 1);
  StubSteer::steer = 1e307;  // finite, but / 0.01 s overflows
  check_safe(c.step(1000000, mm), Status::NotFinite, 0.1, -2.0, 1);
  StubSteer::steer = 0.1;
  const app::ControllerOutput<double> o = c.step(1000000, mm);
  CHECK_EQUAL(int(Status::Ok), int(o.status));
  DOUBLES_EQUAL(0.1, o.cmd.steer_rad, 1e-15);
  DOUBLES_EQUAL(0.0, o.cmd.steer_rate_rad_s, 1e-12);
  CHECK(o.diag.in_proven_region);
  c.step(1010000, mm);
  DOUBLES_EQUAL(4.25, StubSteer::last_hint, 0.0);  // the previous foot point's time
  // A restart forgets the hint.
  CHECK_EQUAL(int(Status::Ok), int(c.start(ref, 0)));
  c.step(2000000, mm);
  DOUBLES_EQUAL(2.0, StubSteer::last_hint, 0.0);
}

// AnyController: an unknown ControllerType is refused; start before configure is NotReady and
// step gives the safe command with the default limits; the baselines refuse a lead-in.
TEST(EvalEdges, AnyControllerRefusalsAndLeadIn) {
  Ref ref;
  eval::AnyController<double, Ref> a;
  CHECK_FALSE(a.configured());
  CHECK_EQUAL(int(Status::NotReady), int(a.start(ref, 0)));
  // Default limits: max_steer 0.6, brake 2.
  check_safe(a.step(0, app::Measurement<double>{0, 0, 0, 1, 0.8}), Status::NotReady, 0.6, -2.0, 1);
  check_safe(a.step(0, app::Measurement<double>{0, 0, 0, -1, kNaN}), Status::NotReady, 0.6, 2.0, -1);
  app::ControllerParams<double> p = params(app::ControllerType::ZeroErrorEps);
  p.controller = static_cast<app::ControllerType>(7);
  CHECK_EQUAL(int(Status::InvalidArgument), int(a.configure(p)));
  CHECK_FALSE(a.configured());
  for (app::ControllerType t : {app::ControllerType::PurePursuit, app::ControllerType::Stanley}) {
    p = params(t);
    p.period_us = 5000;
    CHECK_EQUAL(int(Status::Ok), int(a.configure(p)));
    CHECK_EQUAL(std::int64_t(5000), a.period_us());
    CHECK_EQUAL(int(Status::InvalidArgument), int(a.start(ref, 0, 100000)));
    CHECK_EQUAL(int(Status::Ok), int(a.start(ref, 0, 0)));
  }
  CHECK_EQUAL(int(Status::Ok), int(a.configure(params(app::ControllerType::PlainEps))));
  CHECK_EQUAL(int(Status::Ok), int(a.start(ref, 1000000, 100000)));
}

// AnyController dispatches step() to the selected baseline: bit for bit the command of that
// baseline run alone, and the two baselines differ on the same off-path state.
TEST(EvalEdges, AnyControllerDispatchesEachBaseline) {
  Ref ref;
  const app::Measurement<double> mm{9.5, 0.8, 0.1, 4.0, 0.05};
  eval::PurePursuitController<double, Ref> pp;
  eval::StanleyController<double, Ref> st;
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(params(app::ControllerType::PurePursuit))));
  CHECK_EQUAL(int(Status::Ok), int(st.configure(params(app::ControllerType::Stanley))));
  pp.start(ref, 0);
  st.start(ref, 0);
  const app::ControllerOutput<double> opp = pp.step(2000000, mm);
  const app::ControllerOutput<double> ost = st.step(2000000, mm);
  CHECK_EQUAL(int(Status::Ok), int(opp.status));
  CHECK_EQUAL(int(Status::Ok), int(ost.status));
  CHECK(!(opp.diag.q_eps_r_m == ost.diag.q_eps_r_m));  // goal point vs front-axle foot point
  const app::ControllerOutput<double>* expect[] = {&opp, &ost};
  const app::ControllerType types[] = {app::ControllerType::PurePursuit, app::ControllerType::Stanley};
  for (int i = 0; i < 2; ++i) {
    eval::AnyController<double, Ref> a;
    CHECK_EQUAL(int(Status::Ok), int(a.configure(params(types[i]))));
    CHECK_EQUAL(int(Status::Ok), int(a.start(ref, 0)));
    const app::ControllerOutput<double> o = a.step(2000000, mm);
    CHECK_EQUAL(int(expect[i]->status), int(o.status));
    CHECK(expect[i]->cmd.steer_rad == o.cmd.steer_rad);
    CHECK(expect[i]->cmd.steer_rate_rad_s == o.cmd.steer_rate_rad_s);
    CHECK(expect[i]->cmd.accel_m_s2 == o.cmd.accel_m_s2);
    CHECK(expect[i]->diag.q_eps_m == o.diag.q_eps_m);
    CHECK(expect[i]->diag.q_eps_r_m == o.diag.q_eps_r_m);
  }
  // Stanley's control point is the front axle, pure pursuit's the rear axle.
  DOUBLES_EQUAL(9.5 + 2.5 * std::cos(0.1), ost.diag.q_eps_m.x(), 1e-12);
  DOUBLES_EQUAL(9.5, opp.diag.q_eps_m.x(), 0.0);
}

// saturate_command, each channel in each direction: rate to +-max_rate, then so the angle stays
// within +-max_steer by the end of the period, acceleration to +-max_accel; a steering flag
// already set (by the law) stays set on an unsaturated rate.
TEST(EvalEdges, SaturateCommandEachChannelAndDirection) {
  const app::VehicleLimits<double> v;  // max_steer 0.6, rate 2, accel 4
  const double T = 0.01;
  app::ControllerOutput<double> o;
  app::saturate_command<double>(v, T, 0.0, 3.0, 5.0, o);
  DOUBLES_EQUAL(2.0, o.cmd.steer_rate_rad_s, 0.0);
  DOUBLES_EQUAL(0.02, o.cmd.steer_rad, 1e-15);
  DOUBLES_EQUAL(4.0, o.cmd.accel_m_s2, 0.0);
  CHECK(o.diag.steer_saturated);
  CHECK(o.diag.accel_saturated);
  o = app::ControllerOutput<double>{};
  app::saturate_command<double>(v, T, 0.0, -3.0, -5.0, o);
  DOUBLES_EQUAL(-2.0, o.cmd.steer_rate_rad_s, 0.0);
  DOUBLES_EQUAL(-4.0, o.cmd.accel_m_s2, 0.0);
  CHECK(o.diag.steer_saturated);
  CHECK(o.diag.accel_saturated);
  // Near +max_steer: xi = 1.5 would end at 0.605; cut to (0.6 - 0.595) / T = 0.5.
  o = app::ControllerOutput<double>{};
  app::saturate_command<double>(v, T, 0.595, 1.5, 1.0, o);
  DOUBLES_EQUAL(0.5, o.cmd.steer_rate_rad_s, 1e-12);
  DOUBLES_EQUAL(0.6, o.cmd.steer_rad, 1e-15);
  DOUBLES_EQUAL(1.0, o.cmd.accel_m_s2, 0.0);
  CHECK(o.diag.steer_saturated);
  CHECK_FALSE(o.diag.accel_saturated);
  // Near -max_steer the same to the other side; away from the limit the rate is free.
  o = app::ControllerOutput<double>{};
  app::saturate_command<double>(v, T, -0.595, -1.5, 0.0, o);
  DOUBLES_EQUAL(-0.5, o.cmd.steer_rate_rad_s, 1e-12);
  DOUBLES_EQUAL(-0.6, o.cmd.steer_rad, 1e-15);
  CHECK(o.diag.steer_saturated);
  o = app::ControllerOutput<double>{};
  app::saturate_command<double>(v, T, -0.595, 1.5, -4.0, o);
  DOUBLES_EQUAL(1.5, o.cmd.steer_rate_rad_s, 0.0);
  DOUBLES_EQUAL(-0.58, o.cmd.steer_rad, 1e-15);
  DOUBLES_EQUAL(-4.0, o.cmd.accel_m_s2, 0.0);
  CHECK_FALSE(o.diag.steer_saturated);
  CHECK_FALSE(o.diag.accel_saturated);
  // The law's flag is kept.
  o = app::ControllerOutput<double>{};
  o.diag.steer_saturated = true;
  app::saturate_command<double>(v, T, 0.0, 0.5, 0.0, o);
  DOUBLES_EQUAL(0.5, o.cmd.steer_rate_rad_s, 0.0);
  CHECK(o.diag.steer_saturated);
}

// safe_command: the measured angle, else the last one, else 0, within +-max_steer; braking
// forward on a positive, zero or unknown speed, +brake in reverse gear on a negative one.
TEST(EvalEdges, SafeCommandHeldAngleAndDirection) {
  const app::VehicleLimits<double> v;  // max_steer 0.6, brake 2
  app::ControllerOutput<double> o;
  double last = 0.3;
  app::safe_command<double>(v, app::Measurement<double>{0, 0, 0, kNaN, kNaN}, last, Status::NotFinite, o);
  check_safe(o, Status::NotFinite, 0.3, -2.0, 1);
  DOUBLES_EQUAL(0.3, last, 0.0);
  last = kNaN;
  app::safe_command<double>(v, app::Measurement<double>{0, 0, 0, -0.5, kInf}, last, Status::NotFinite, o);
  check_safe(o, Status::NotFinite, 0.0, 2.0, -1);
  DOUBLES_EQUAL(0.0, last, 0.0);
  app::safe_command<double>(v, app::Measurement<double>{0, 0, 0, 0.0, -1.0}, last, Status::OutOfRange, o);
  check_safe(o, Status::OutOfRange, -0.6, -2.0, 1);
  DOUBLES_EQUAL(-0.6, last, 0.0);
  last = 5.0;
  app::safe_command<double>(v, app::Measurement<double>{0, 0, 0, -kInf, kNaN}, last, Status::NotReady, o);
  check_safe(o, Status::NotReady, 0.6, -2.0, 1);  // unknown speed: as forward
}

// standstill_command: brakes against the measured motion; at rest (or unknown speed) holds in the
// gear asked (-brake forward, +brake reverse); a vehicle still rolling the other way keeps its gear.
TEST(EvalEdges, StandstillCommandEachDirection) {
  const app::VehicleLimits<double> v;  // brake 2
  struct Case {
    double v_m_s;
    std::int8_t gear;
    double accel;
    int gear_out;
  };
  const Case cases[] = {{1.0, 1, -2.0, 1},    {1.0, -1, -2.0, 1},  {-1.0, -1, 2.0, -1}, {-1.0, 1, 2.0, -1},
                        {0.0, 1, -2.0, 1},    {0.0, -1, 2.0, -1},  {kNaN, -1, 2.0, -1}, {kNaN, 1, -2.0, 1},
                        {0.0005, -1, -2.0, -1}};
  for (const Case& c : cases) {
    app::ControllerOutput<double> o;
    double last = 0.0;
    app::standstill_command<double>(v, app::Measurement<double>{0, 0, 0, c.v_m_s, 0.2}, last, c.gear,
                                    Status::Ok, o);
    CHECK_EQUAL(int(Status::Ok), int(o.status));
    CHECK(o.standstill);
    DOUBLES_EQUAL(c.accel, o.cmd.accel_m_s2, 0.0);
    CHECK_EQUAL(c.gear_out, int(o.cmd.gear));
    DOUBLES_EQUAL(0.2, o.cmd.steer_rad, 0.0);
    DOUBLES_EQUAL(0.0, o.cmd.steer_rate_rad_s, 0.0);
  }
}

// The pure-pursuit law for S: refusals of non-finite or negative look-ahead gains and of a bad
// vehicle geometry or search window; unconfigured NotReady; the reference ending before the goal
// (OutOfRange); a non-finite pose (NotFinite).
template <class S>
static void pure_pursuit_law_edges() {
  const S nan = not_finite<S>();
  EndLine<S> ref;
  control::PurePursuit<S> pp;
  const control::PurePursuitParams<S> good;
  CHECK_EQUAL(int(Status::NotReady), int(pp.step(ref, S(1), S(0), Vec2<S>(S(5), S(0)), S(0), S(5)).status));
  control::PurePursuitParams<S> p = good;
  p.k_lookahead_s = nan;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(p, S(2.5), S(0.6))));
  p = good;
  p.l_min_m = nan;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(p, S(2.5), S(0.6))));
  p = good;
  p.k_lookahead_s = S(-0.1);
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(p, S(2.5), S(0.6))));
  p = good;
  p.search_back_s = S(-0.5);
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(p, S(2.5), S(0.6))));
  p = good;
  p.search_ahead_s = nan;
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(p, S(2.5), S(0.6))));
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(good, S(0), S(0.6))));
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(good, S(2.5), nan)));
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.configure(good, S(2.5), S(0))));
  CHECK_EQUAL(int(Status::NotReady), int(pp.step(ref, S(1), S(0), Vec2<S>(S(5), S(0)), S(0), S(5)).status));
  p = good;
  p.k_lookahead_s = S(0);  // zero growth is allowed
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(p, S(2.5), S(0.6))));
  DOUBLES_EQUAL(2.0, to_double(pp.lookahead_m(S(7))), 0.0);
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(good, S(2.5), S(0.6))));
  // l_d = 0.6 * 5 + 2 = 5 m from x = 48 (t = 9.6 s) is past the end at 50 m.
  const control::GeometricSteer<S> g = pp.step(ref, S(9.6), S(0), Vec2<S>(S(48), S(0)), S(0), S(5));
  CHECK_EQUAL(int(Status::OutOfRange), int(g.status));
  // Non-finite pose: the foot-point search refuses it.
  CHECK_EQUAL(int(Status::NotFinite), int(pp.step(ref, S(1), S(0), Vec2<S>(S(5), S(0)), nan, S(5)).status));
  // On the line 2 s before the end: straight ahead, goal 5 m ahead.
  const control::GeometricSteer<S> h = pp.step(ref, S(8), S(0), Vec2<S>(S(40), S(0)), S(0), S(5));
  CHECK_EQUAL(int(Status::Ok), int(h.status));
  DOUBLES_EQUAL(0.0, to_double(h.steer_rad), 1e-5);
  DOUBLES_EQUAL(5.0, to_double(h.lookahead_m), 1e-4);
}
TEST(EvalEdges, PurePursuitLawEdgesDouble) { pure_pursuit_law_edges<double>(); }
TEST(EvalEdges, PurePursuitLawEdgesFloat) { pure_pursuit_law_edges<float>(); }
TEST(EvalEdges, PurePursuitLawEdgesFixed) { pure_pursuit_law_edges<Fixed>(); }

// Float: a look-ahead of 1e-12 m (below float's epsilon 1.2e-7) is refused like in double.
TEST(EvalEdges, PurePursuitVanishingLookaheadFloat) {
  EndLine<float> ref;
  control::PurePursuit<float> pp;
  control::PurePursuitParams<float> p;
  p.k_lookahead_s = 0.0f;
  p.l_min_m = 1e-12f;
  CHECK_EQUAL(int(Status::Ok), int(pp.configure(p, 2.5f, 0.6f)));
  CHECK_EQUAL(int(Status::InvalidArgument), int(pp.step(ref, 0.0f, 0.0f, Vec2<float>(0, 0), 0.0f, 0.0f).status));
}

// The Stanley law for S: refusals of a non-finite or non-positive gain or softening speed;
// unconfigured NotReady; a non-finite pose NotFinite; reversing at -3 m/s uses v = 0 in the
// softening: delta = atan(k e / k_soft) with e = 1 m, k = 0.5, k_soft = 1.
template <class S>
static void stanley_law_edges(double tol) {
  const S nan = not_finite<S>();
  EndLine<S> ref;
  control::Stanley<S> st;
  const control::StanleyParams<S> good;
  CHECK_EQUAL(int(Status::NotReady), int(st.step(ref, S(1), S(0), Vec2<S>(S(5), S(0)), S(0), S(5)).status));
  control::StanleyParams<S> p = good;
  p.k_gain = nan;
  CHECK_EQUAL(int(Status::InvalidArgument), int(st.configure(p, S(2.5), S(0.6))));
  p = good;
  p.k_soft_m_s = nan;
  CHECK_EQUAL(int(Status::InvalidArgument), int(st.configure(p, S(2.5), S(0.6))));
  p = good;
  p.k_gain = S(0);
  CHECK_EQUAL(int(Status::InvalidArgument), int(st.configure(p, S(2.5), S(0.6))));
  p = good;
  p.k_soft_m_s = S(0);
  CHECK_EQUAL(int(Status::InvalidArgument), int(st.configure(p, S(2.5), S(0.6))));
  CHECK_EQUAL(int(Status::InvalidArgument), int(st.configure(good, nan, S(0.6))));
  CHECK_EQUAL(int(Status::NotReady), int(st.step(ref, S(1), S(0), Vec2<S>(S(5), S(0)), S(0), S(5)).status));
  p = good;
  p.k_gain = S(0.5);
  CHECK_EQUAL(int(Status::Ok), int(st.configure(p, S(2.5), S(0.6))));
  CHECK_EQUAL(int(Status::NotFinite), int(st.step(ref, S(1), S(0), Vec2<S>(nan, S(0)), S(0), S(5)).status));
  const control::GeometricSteer<S> g = st.step(ref, S(2), S(0), Vec2<S>(S(7.5), S(-1)), S(0), S(-3));
  CHECK_EQUAL(int(Status::Ok), int(g.status));
  DOUBLES_EQUAL(1.0, to_double(g.cross_track_m), 1e2 * tol);
  DOUBLES_EQUAL(std::atan(0.5), to_double(g.steer_rad), 1e2 * tol);
  CHECK_FALSE(g.saturated);
}
TEST(EvalEdges, StanleyLawEdgesDouble) { stanley_law_edges<double>(1e-7); }
TEST(EvalEdges, StanleyLawEdgesFloat) { stanley_law_edges<float>(2e-4); }
TEST(EvalEdges, StanleyLawEdgesFixed) { stanley_law_edges<Fixed>(4096.0 * ztrack_test::resolution<Fixed>()); }

// validate(BicycleParams) and map_to_bicycle for S: each parameter non-finite or out of range
// (max_steer at exactly the bound pi/2 too) is InvalidArgument; each non-finite state field and
// each non-finite tracker output field is NotFinite, with a zero command.
template <class S>
static void bicycle_checks() {
  const S nan = not_finite<S>();
  control::BicycleParams<S> good;
  good.wheelbase_m = S(2.5);
  good.v_min_steer_m_s = S(0.5);
  good.max_steer_rad = S(0.6);
  good.max_steer_rate_rad_s = S(1);
  CHECK_EQUAL(int(Status::Ok), int(control::validate<S>(good)));
  S control::BicycleParams<S>::*fields[] = {
      &control::BicycleParams<S>::wheelbase_m, &control::BicycleParams<S>::v_min_steer_m_s,
      &control::BicycleParams<S>::max_steer_rad, &control::BicycleParams<S>::max_steer_rate_rad_s,
      &control::BicycleParams<S>::low_speed_steer_gain_per_s};
  for (S control::BicycleParams<S>::*f : fields) {
    for (S bad : {nan, S(0), S(-1)}) {
      control::BicycleParams<S> p = good;
      p.*f = bad;
      CHECK_EQUAL(int(Status::InvalidArgument), int(control::validate<S>(p)));
    }
  }
  control::BicycleParams<S> p = good;
  p.max_steer_rad = c<S>(0.5) * m::pi<S>();
  CHECK_EQUAL(int(Status::InvalidArgument), int(control::validate<S>(p)));
  control::TrackerOutput<S> t;
  t.status = Status::Ok;
  t.a_m_s2 = S(0.5);
  t.alpha_rad_s2 = S(0.1);
  t.omega_r_rad_s = S(0.2);
  const control::VehicleState<S> x = control::bicycle_vehicle_state<S>(S(0), S(0), S(0), S(3), S(0.1), S(2.5));
  CHECK_EQUAL(int(Status::Ok), int(control::map_to_bicycle<S>(t, x, good).status));
  S control::VehicleState<S>::*xf[] = {&control::VehicleState<S>::x_m,         &control::VehicleState<S>::y_m,
                                        &control::VehicleState<S>::psi_rad,     &control::VehicleState<S>::v_m_s,
                                        &control::VehicleState<S>::omega_rad_s, &control::VehicleState<S>::phi_rad};
  for (S control::VehicleState<S>::*f : xf) {
    control::VehicleState<S> xb = x;
    xb.*f = nan;
    const control::BicycleCommand<S> cmd = control::map_to_bicycle<S>(t, xb, good);
    CHECK_EQUAL(int(Status::NotFinite), int(cmd.status));
    DOUBLES_EQUAL(0.0, to_double(cmd.a_m_s2), 0.0);
    DOUBLES_EQUAL(0.0, to_double(cmd.xi_rad_s), 0.0);
  }
  S control::TrackerOutput<S>::*tf[] = {&control::TrackerOutput<S>::a_m_s2, &control::TrackerOutput<S>::alpha_rad_s2,
                                        &control::TrackerOutput<S>::omega_r_rad_s};
  for (S control::TrackerOutput<S>::*f : tf) {
    control::TrackerOutput<S> tb = t;
    tb.*f = nan;
    const control::BicycleCommand<S> cmd = control::map_to_bicycle<S>(tb, x, good);
    CHECK_EQUAL(int(Status::NotFinite), int(cmd.status));
    DOUBLES_EQUAL(0.0, to_double(cmd.a_m_s2), 0.0);
    DOUBLES_EQUAL(0.0, to_double(cmd.xi_rad_s), 0.0);
  }
}
TEST(EvalEdges, BicycleChecksDouble) { bicycle_checks<double>(); }
TEST(EvalEdges, BicycleChecksFloat) { bicycle_checks<float>(); }
TEST(EvalEdges, BicycleChecksFixed) { bicycle_checks<Fixed>(); }
